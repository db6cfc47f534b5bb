#!/usr/bin/env python3
"""Stream a candump log into an slcan adapter (the firmware under QEMU) over a Unix socket.

The host side of docs/background.md section 7.2: QEMU exposes the board's UART as an AF_UNIX stream socket
(-chardev socket,path=...,server=on), and the firmware plays the slcan adapter on it (section 5). This
script

  1. connects, retrying until --connect-timeout since QEMU may still be starting;
  2. sends "C", "S<bitrate>", "O" and requires a CR answer to each;
  3. sends every classical frame of --log as an slcan line, paced by the log's timestamps divided by
     --speed; CAN FD records (id##...), error frames (CAN_ERR_FLAG ids) and malformed lines are skipped
     and counted;
  4. meanwhile a reader thread takes every line coming back: CR/BEL answers are counted, t/T/r/R frame
     lines go to --out as a candump log stamped with host monotonic time since the start of streaming
     (unscaled by --speed) plus the log's first timestamp, on interface can0;
  5. keeps reading for --tail seconds after the last frame, then prints a summary.

Progress goes to stderr once per second. Exit status:
  0  the session worked: handshake answered CR, every frame sent and answered CR, no malformed line back
  1  the session went wrong (BEL answers, missing answers, malformed lines back, link lost)
  2  bad arguments, unreadable log or unwritable output
  3  could not connect to the socket
  4  the adapter refused or did not answer the C/S/O handshake

Python 3 standard library only.
"""

from __future__ import annotations

import argparse
import dataclasses
import queue
import re
import select
import socket
import sys
import threading
import time
from typing import Iterator, List, Optional, Tuple

EXIT_OK = 0
EXIT_SESSION_FAILED = 1
EXIT_USAGE = 2
EXIT_NO_CONNECTION = 3
EXIT_HANDSHAKE_FAILED = 4

CAN_SFF_MASK = 0x7FF
CAN_EFF_MASK = 0x1FFFFFFF
CAN_ERR_FLAG = 0x20000000
MAX_CLASSICAL_DATA = 8

SLCAN_OK = b"\r"
SLCAN_BELL = b"\a"
# The longest classical line (extended id, 8 bytes, timestamp) without its CR: slcan's SLC_MTU - 3.
SLCAN_MAX_LINE = len("T1111222281122334455667788EA5F")

PROGRAM = "slcan_stream"


@dataclasses.dataclass(frozen=True)
class Frame:
    """A classical CAN frame; `length` is the payload length, or the requested length of an RTR frame."""

    can_id: int
    extended: bool = False
    rtr: bool = False
    data: bytes = b""
    length: int = 0

    @staticmethod
    def data_frame(can_id: int, data: bytes, extended: bool = False) -> "Frame":
        return Frame(can_id=can_id, extended=extended, data=bytes(data), length=len(data))

    @staticmethod
    def remote_frame(can_id: int, length: int = 0, extended: bool = False) -> "Frame":
        return Frame(can_id=can_id, extended=extended, rtr=True, length=length)


# --- candump log input -------------------------------------------------------------------------------

# Kinds of candump log lines.
RECORD_FRAME = "frame"
RECORD_FD = "fd"
RECORD_ERROR = "error"
RECORD_MALFORMED = "malformed"
RECORD_IGNORED = "ignored"  # blank lines and comments (anything not starting with '('), as canplayer

_LOG_LINE = re.compile(r"^\((\d+)\.(\d{1,9})\)\s+(\S+)\s+(\S+)(?:\s.*)?$")
_HEX = re.compile(r"^[0-9A-Fa-f]*$")


@dataclasses.dataclass(frozen=True)
class LogRecord:
    kind: str
    time_us: Optional[int] = None  # every kind but RECORD_IGNORED and unparsable lines
    frame: Optional[Frame] = None  # RECORD_FRAME only
    reason: str = ""  # RECORD_MALFORMED only


def _fraction_to_us(digits: str) -> int:
    # 6 digits are microseconds (candump -l), 9 nanoseconds (upstream -N); scale anything in between.
    return int(digits.ljust(9, "0")) // 1000


def parse_candump_line(line: str) -> LogRecord:
    """Classifies one candump log line (compact format, docs/background.md section 3.1)."""
    text = line.strip()
    if not text.startswith("("):
        return LogRecord(RECORD_IGNORED)
    match = _LOG_LINE.match(text)
    if match is None:
        return LogRecord(RECORD_MALFORMED, reason="not '(sec.usec) interface frame'")
    time_us = int(match.group(1)) * 1_000_000 + _fraction_to_us(match.group(2))
    token = match.group(4)
    identifier, separator, rest = token.partition("#")
    if not separator:
        return LogRecord(RECORD_MALFORMED, time_us, reason="no '#' in the frame")
    if len(identifier) not in (3, 8) or not _HEX.match(identifier):
        return LogRecord(RECORD_MALFORMED, time_us, reason="identifier is not 3 or 8 hex digits")
    can_id = int(identifier, 16)
    extended = len(identifier) == 8
    if rest.startswith("#"):
        return LogRecord(RECORD_FD, time_us)  # CAN FD: slcan carries classical frames only
    if "#" in rest or ":" in rest:
        return LogRecord(RECORD_MALFORMED, time_us, reason="not a classical frame (CAN XL?)")
    if extended and can_id & CAN_ERR_FLAG:
        return LogRecord(RECORD_ERROR, time_us)
    if can_id > (CAN_EFF_MASK if extended else CAN_SFF_MASK):
        return LogRecord(RECORD_MALFORMED, time_us, reason="identifier out of range")
    frame, reason = _parse_payload(can_id, extended, rest)
    if frame is None:
        return LogRecord(RECORD_MALFORMED, time_us, reason=reason)
    return LogRecord(RECORD_FRAME, time_us, frame)


def _parse_payload(can_id: int, extended: bool, text: str) -> Tuple[Optional[Frame], str]:
    if text[:1] in ("R", "r"):
        length_text = text[1:]
        if length_text == "":
            return Frame.remote_frame(can_id, 0, extended), ""
        if len(length_text) == 1 and length_text.isdigit() and int(length_text) <= MAX_CLASSICAL_DATA:
            return Frame.remote_frame(can_id, int(length_text), extended), ""
        return None, "bad RTR length"
    # Upstream's len8_dlc suffix ("_E" after 8 bytes) has no slcan form: the frame goes out with 8 bytes.
    body, underscore, _ = text.partition("_")
    digits = body.replace(".", "")
    if not _HEX.match(digits) or len(digits) % 2 != 0:
        return None, "data is not whole hex bytes"
    data = bytes.fromhex(digits)
    if len(data) > MAX_CLASSICAL_DATA:
        return None, "more than 8 data bytes"
    if underscore and len(data) != MAX_CLASSICAL_DATA:
        return None, "a raw DLC suffix needs 8 data bytes"
    return Frame.data_frame(can_id, data, extended), ""


def read_log(path: str) -> Iterator[LogRecord]:
    with open(path, "r", encoding="ascii", errors="replace") as log:
        for line in log:
            yield parse_candump_line(line)


@dataclasses.dataclass
class LogSummary:
    first_time_us: Optional[int] = None  # of the first record with a timestamp, whatever its kind
    frames: int = 0


def survey_log(path: str) -> LogSummary:
    """First pass: the time origin and the number of frames, before anything is sent."""
    summary = LogSummary()
    for record in read_log(path):
        if summary.first_time_us is None and record.time_us is not None:
            summary.first_time_us = record.time_us
        if record.kind == RECORD_FRAME:
            summary.frames += 1
    return summary


# --- slcan -------------------------------------------------------------------------------------------


def format_slcan(frame: Frame) -> bytes:
    """The frame's slcan line with its CR, upper-case hex as the kernel writes it."""
    if frame.rtr:
        kind = "R" if frame.extended else "r"
    else:
        kind = "T" if frame.extended else "t"
    identifier = f"{frame.can_id:08X}" if frame.extended else f"{frame.can_id:03X}"
    data = "" if frame.rtr else frame.data.hex().upper()
    return f"{kind}{identifier}{frame.length}{data}\r".encode("ascii")


def parse_slcan_frame(text: str) -> Optional[Frame]:
    """Parses a t/T/r/R line without its CR; None unless it is a valid classical frame.

    Accepts either hex case, an optional 4-digit Z1 timestamp (ignored), and RTR lines without a DLC.
    """
    if not text or text[0] not in "tTrR" or len(text) > SLCAN_MAX_LINE:
        return None
    extended = text[0] in "TR"
    rtr = text[0] in "rR"
    id_digits = 8 if extended else 3
    identifier = text[1 : 1 + id_digits]
    if len(identifier) != id_digits or not _HEX.match(identifier):
        return None
    can_id = int(identifier, 16)
    if can_id > (CAN_EFF_MASK if extended else CAN_SFF_MASK):
        return None
    rest = text[1 + id_digits :]
    if rest == "":
        return Frame.remote_frame(can_id, 0, extended) if rtr else None
    if not ("0" <= rest[0] <= "8"):
        return None
    length = int(rest[0])
    data_digits = 0 if rtr else 2 * length
    payload, trailer = rest[1 : 1 + data_digits], rest[1 + data_digits :]
    if len(payload) != data_digits or not _HEX.match(payload):
        return None
    if trailer and (len(trailer) != 4 or not _HEX.match(trailer) or int(trailer, 16) >= 60000):
        return None
    if rtr:
        return Frame.remote_frame(can_id, length, extended)
    return Frame.data_frame(can_id, bytes.fromhex(payload), extended)


_TERMINATOR = re.compile(rb"[\r\a]")


class ReplySplitter:
    """Cuts the adapter's byte stream at CR and BEL (the kernel driver ends a message on either).

    feed() returns (text, terminator) pairs: an empty text is a bare answer (CR: OK, BEL: error); a
    non-empty one is a line the adapter sent (a frame, or anything else). A line running past
    SLCAN_MAX_LINE characters is kept whole but can never parse as a frame.
    """

    def __init__(self) -> None:
        self._pending = bytearray()

    def feed(self, data: bytes) -> List[Tuple[str, bytes]]:
        messages = []
        begin = 0
        for terminator in _TERMINATOR.finditer(data):
            self._pending += data[begin : terminator.start()]
            messages.append((self._pending.decode("ascii", errors="replace"), terminator.group()))
            self._pending.clear()
            begin = terminator.end()
        self._pending += data[begin:]
        return messages

    @property
    def pending(self) -> bytes:
        return bytes(self._pending)


# --- candump log output ------------------------------------------------------------------------------


def format_candump(time_us: int, interface: str, frame: Frame) -> str:
    """One candump -L line: (sec.usec) with exactly 6 fractional digits (Debian's canplayer needs them)."""
    seconds, micros = divmod(max(time_us, 0), 1_000_000)
    identifier = f"{frame.can_id:08X}" if frame.extended else f"{frame.can_id:03X}"
    if frame.rtr:
        payload = "R" if frame.length == 0 else f"R{frame.length}"
    else:
        payload = frame.data.hex().upper()
    return f"({seconds:010d}.{micros:06d}) {interface} {identifier}#{payload}\n"


# --- the session -------------------------------------------------------------------------------------


class SessionError(Exception):
    def __init__(self, message: str, status: int) -> None:
        super().__init__(message)
        self.status = status


def connect(path: str, timeout_s: float) -> socket.socket:
    """Connects to the Unix socket, retrying while it does not exist or nobody listens yet."""
    deadline = time.monotonic() + timeout_s
    last_error: Optional[OSError] = None
    while True:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            sock.connect(path)
            return sock
        except (FileNotFoundError, ConnectionRefusedError) as error:
            sock.close()
            last_error = error
        except OSError as error:
            sock.close()
            raise SessionError(f"cannot connect to {path}: {error.strerror or error}", EXIT_NO_CONNECTION)
        if time.monotonic() >= deadline:
            reason = last_error.strerror if last_error is not None else "timed out"
            raise SessionError(
                f"cannot connect to {path} within {timeout_s:g} s: {reason} (is QEMU running?)",
                EXIT_NO_CONNECTION,
            )
        time.sleep(0.05)


@dataclasses.dataclass
class Counters:
    sent: int = 0
    skipped_fd: int = 0
    skipped_error: int = 0
    skipped_malformed: int = 0
    received: int = 0
    cr_answers: int = 0
    bel_answers: int = 0
    malformed_back: int = 0

    @property
    def skipped(self) -> int:
        return self.skipped_fd + self.skipped_error + self.skipped_malformed


class Reader(threading.Thread):
    """Takes everything the adapter sends: answers go to a queue (and are counted), frames are kept with
    their host arrival time."""

    def __init__(self, sock: socket.socket, counters: Counters, lock: threading.Lock) -> None:
        super().__init__(name="slcan-reader", daemon=True)
        self._sock = sock
        self._counters = counters
        self._lock = lock
        self._splitter = ReplySplitter()
        self.answers: "queue.Queue[bytes]" = queue.Queue()
        self.frames: List[Tuple[float, Frame]] = []
        self.malformed_examples: List[str] = []
        self.link_error: Optional[str] = None
        self._stop_event = threading.Event()

    def stop(self) -> None:
        self._stop_event.set()

    def run(self) -> None:
        while not self._stop_event.is_set():
            try:
                readable, _, _ = select.select([self._sock], [], [], 0.05)
                if not readable:
                    continue
                data = self._sock.recv(4096)
            except OSError as error:
                self.link_error = f"reading from the adapter failed: {error}"
                return
            if not data:
                self.link_error = "the adapter closed the connection"
                return
            self._take(time.monotonic(), data)

    def _take(self, arrival: float, data: bytes) -> None:
        for text, terminator in self._splitter.feed(data):
            with self._lock:
                if text == "":
                    if terminator == SLCAN_OK:
                        self._counters.cr_answers += 1
                    else:
                        self._counters.bel_answers += 1
                    self.answers.put(terminator)
                    continue
                frame = parse_slcan_frame(text) if terminator == SLCAN_OK else None
                if frame is None:
                    self._counters.malformed_back += 1
                    if len(self.malformed_examples) < 5:
                        self.malformed_examples.append(repr(text + terminator.decode("ascii")))
                    continue
                self._counters.received += 1
                self.frames.append((arrival, frame))


class Progress:
    """One status line on stderr per second of streaming."""

    def __init__(self, counters: Counters, lock: threading.Lock, total: int, quiet: bool) -> None:
        self._counters = counters
        self._lock = lock
        self._total = total
        self._quiet = quiet
        self._start = time.monotonic()
        self._next = self._start + 1.0

    def tick(self) -> None:
        now = time.monotonic()
        if self._quiet or now < self._next:
            return
        self._next += 1.0 * (1 + int((now - self._next) // 1.0))
        with self._lock:
            c = dataclasses.replace(self._counters)
        print(
            f"{PROGRAM}: {now - self._start:6.1f} s sent {c.sent}/{self._total} skipped {c.skipped} "
            f"received {c.received} bel {c.bel_answers}",
            file=sys.stderr,
            flush=True,
        )


def wait_until(deadline: float, progress: Progress) -> None:
    """Sleeps in short steps so that progress keeps being reported across gaps in the log."""
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return
        time.sleep(min(remaining, 0.1))
        progress.tick()


def expect_answer(reader: Reader, command: str, timeout_s: float) -> None:
    try:
        answer = reader.answers.get(timeout=timeout_s)
    except queue.Empty:
        detail = f": {reader.link_error}" if reader.link_error else ""
        raise SessionError(f"no answer to {command!r} within {timeout_s:g} s{detail}", EXIT_HANDSHAKE_FAILED)
    if answer != SLCAN_OK:
        raise SessionError(f"the adapter answered BEL to {command!r}", EXIT_HANDSHAKE_FAILED)


def send(sock: socket.socket, data: bytes) -> None:
    try:
        sock.sendall(data)
    except socket.timeout:
        raise SessionError("the adapter stopped reading (send timed out)", EXIT_SESSION_FAILED)
    except OSError as error:
        raise SessionError(f"sending to the adapter failed: {error}", EXIT_SESSION_FAILED)


def stream_log(
    sock: socket.socket,
    path: str,
    first_time_us: int,
    speed: float,
    start: float,
    counters: Counters,
    lock: threading.Lock,
    progress: Progress,
    reader: Reader,
) -> None:
    for record in read_log(path):
        if reader.link_error is not None:
            raise SessionError(reader.link_error, EXIT_SESSION_FAILED)
        if record.kind == RECORD_IGNORED:
            continue
        if record.kind != RECORD_FRAME:
            with lock:
                if record.kind == RECORD_FD:
                    counters.skipped_fd += 1
                elif record.kind == RECORD_ERROR:
                    counters.skipped_error += 1
                else:
                    counters.skipped_malformed += 1
            continue
        assert record.time_us is not None and record.frame is not None
        # A log going backwards sends at once rather than waiting for a time already passed.
        wait_until(start + (record.time_us - first_time_us) / 1e6 / speed, progress)
        send(sock, format_slcan(record.frame))
        with lock:
            counters.sent += 1
        progress.tick()


def write_output(path: str, frames: List[Tuple[float, Frame]], start: float, first_time_us: int) -> None:
    with open(path, "w", encoding="ascii") as out:
        for arrival, frame in frames:
            out.write(format_candump(first_time_us + round((arrival - start) * 1e6), "can0", frame))


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number")
    return value


def non_negative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not a non-negative number")
    return value


def parse_arguments(argv: Optional[List[str]]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog=PROGRAM, description="Stream a candump log into an slcan adapter over a Unix socket."
    )
    parser.add_argument("--socket", required=True, help="AF_UNIX stream socket of the adapter (QEMU chardev)")
    parser.add_argument("--log", required=True, help="candump log to send (compact format, candump -l/-L)")
    parser.add_argument("--out", required=True, help="candump log of the frames coming back")
    parser.add_argument("--speed", type=positive_float, default=1.0, help="replay speed factor (default 1.0)")
    parser.add_argument(
        "--tail", type=non_negative_float, default=1.0, help="seconds to keep reading after the last frame"
    )
    parser.add_argument(
        "--connect-timeout", type=non_negative_float, default=10.0, help="seconds to retry connecting"
    )
    parser.add_argument(
        "--answer-timeout", type=positive_float, default=2.0, help="seconds to wait for each handshake answer"
    )
    parser.add_argument(
        "--bitrate", type=int, choices=range(9), default=6, help="S command index, 0..8 (default 6: 500k)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    return parser.parse_args(argv)


def run(args: argparse.Namespace) -> int:
    try:
        survey = survey_log(args.log)
    except OSError as error:
        raise SessionError(f"cannot read log '{args.log}': {error.strerror or error}", EXIT_USAGE)
    try:
        open(args.out, "w", encoding="ascii").close()  # fail before connecting, not after the session
    except OSError as error:
        raise SessionError(f"cannot write output log '{args.out}': {error.strerror or error}", EXIT_USAGE)
    first_time_us = survey.first_time_us if survey.first_time_us is not None else 0
    if survey.frames == 0:
        print(f"{PROGRAM}: warning: '{args.log}' holds no classical CAN frames", file=sys.stderr)

    counters = Counters()
    lock = threading.Lock()
    sock = connect(args.socket, args.connect_timeout)
    # Blocking sends with a deadline: QEMU stops reading while the UART is busy, which is flow control,
    # but a stall this long means the firmware is not reading at all.
    sock.settimeout(10.0)
    reader = Reader(sock, counters, lock)
    reader.start()
    try:
        for command in ("C", f"S{args.bitrate}", "O"):
            send(sock, f"{command}\r".encode("ascii"))
            expect_answer(reader, command, args.answer_timeout)
        handshake_answers = 3

        start = time.monotonic()
        progress = Progress(counters, lock, survey.frames, args.quiet)
        stream_log(sock, args.log, first_time_us, args.speed, start, counters, lock, progress, reader)
        wait_until(time.monotonic() + args.tail, progress)
    finally:
        reader.stop()
        reader.join(timeout=2.0)
        sock.close()

    with lock:
        frames = list(reader.frames)
        c = dataclasses.replace(counters)
    try:
        write_output(args.out, frames, start, first_time_us)
    except OSError as error:
        raise SessionError(f"cannot write output log '{args.out}': {error.strerror or error}", EXIT_USAGE)

    print(
        f"{PROGRAM}: sent {c.sent} frames, skipped {c.skipped} (fd {c.skipped_fd}, error {c.skipped_error}, "
        f"malformed {c.skipped_malformed}), received {c.received}, "
        f"CR answers {c.cr_answers - handshake_answers}, "
        f"BEL answers {c.bel_answers}, malformed returned lines {c.malformed_back}",
        file=sys.stderr,
    )
    return verdict(c, handshake_answers, reader)


def verdict(c: Counters, handshake_answers: int, reader: Reader) -> int:
    problems = []
    if reader.link_error is not None:
        problems.append(reader.link_error)
    if c.bel_answers > 0:
        problems.append(f"{c.bel_answers} frame(s) answered BEL")
    missing = c.sent - (c.cr_answers + c.bel_answers - handshake_answers)
    if missing > 0:
        problems.append(f"{missing} frame(s) got no answer")
    elif missing < 0:
        problems.append(f"{-missing} answer(s) more than frames sent")
    if c.malformed_back > 0:
        examples = ", ".join(reader.malformed_examples)
        problems.append(f"{c.malformed_back} malformed line(s) came back, e.g. {examples}")
    for problem in problems:
        print(f"{PROGRAM}: error: {problem}", file=sys.stderr)
    return EXIT_SESSION_FAILED if problems else EXIT_OK


def main(argv: Optional[List[str]] = None) -> int:
    args = parse_arguments(argv)
    try:
        return run(args)
    except SessionError as error:
        print(f"{PROGRAM}: {error}", file=sys.stderr)
        return error.status
    except KeyboardInterrupt:
        print(f"{PROGRAM}: interrupted", file=sys.stderr)
        return EXIT_SESSION_FAILED


if __name__ == "__main__":
    sys.exit(main())
