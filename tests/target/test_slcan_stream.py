"""Tests of slcan_stream.py: its parsers and formatters against the examples of docs/background.md 3.1
and 6, and whole sessions against an in-process fake slcan adapter on a Unix socket.

Run: python3 -m unittest discover -s tests/target -p 'test_slcan_stream.py' -v
"""

from __future__ import annotations

import contextlib
import io
import os
import socket
import sys
import tempfile
import threading
import time
import unittest
from typing import Callable, List, Optional

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import slcan_stream as ss  # noqa: E402  (the script lives next to this file)
from slcan_stream import Frame  # noqa: E402

T0 = 1_700_000_000_000_000  # 1700000000.000000 s in microseconds


class CandumpParsing(unittest.TestCase):
    def parse(self, line: str) -> ss.LogRecord:
        return ss.parse_candump_line(line)

    def test_classical_frames(self) -> None:
        record = self.parse("(1700000000.123456) can0 123#DEADBEEF")
        self.assertEqual(record.kind, ss.RECORD_FRAME)
        self.assertEqual(record.time_us, T0 + 123456)
        self.assertEqual(record.frame, Frame.data_frame(0x123, b"\xde\xad\xbe\xef"))

        self.assertEqual(self.parse("(1700000000.000000) vcan0 12345678#11.22.33").frame,
                         Frame.data_frame(0x12345678, b"\x11\x22\x33", extended=True))
        self.assertEqual(self.parse("(1700000000.000000) can0 7ff#").frame, Frame.data_frame(0x7FF, b""))
        self.assertEqual(self.parse("(1700000000.000000) can0 0aB#c0ffee").frame,
                         Frame.data_frame(0x0AB, b"\xc0\xff\xee"))

    def test_remote_frames(self) -> None:
        self.assertEqual(self.parse("(1.000000) can0 123#R").frame, Frame.remote_frame(0x123, 0))
        self.assertEqual(self.parse("(1.000000) can0 123#r5").frame, Frame.remote_frame(0x123, 5))
        self.assertEqual(self.parse("(1.000000) can0 1ABCDEF0#R8").frame,
                         Frame.remote_frame(0x1ABCDEF0, 8, extended=True))

    def test_timestamps_and_trailing_tokens(self) -> None:
        # 9 digits are nanoseconds; " R"/" T" (candump -x) and other tokens are ignored.
        self.assertEqual(self.parse("(1700000000.123456789) can0 123#").time_us, T0 + 123456)
        record = self.parse("(1700000000.000001)  can0   123#01 R")
        self.assertEqual(record.kind, ss.RECORD_FRAME)
        self.assertEqual(record.time_us, T0 + 1)

    def test_fd_and_error_frames_are_classified_for_skipping(self) -> None:
        self.assertEqual(self.parse("(1.000000) can0 123##1112233").kind, ss.RECORD_FD)
        self.assertEqual(self.parse("(1.000000) can0 12345678##0").kind, ss.RECORD_FD)
        self.assertEqual(self.parse("(1.000000) can0 20000080#0000000000000000").kind, ss.RECORD_ERROR)
        self.assertEqual(self.parse("(1.000000) can0 20000004#0000000000000000").kind, ss.RECORD_ERROR)

    def test_comments_and_blank_lines_are_ignored(self) -> None:
        for line in ["", "\n", "# comment", "DROPCOUNT: 3", "vcan0  123   [4]  DE AD BE EF"]:
            self.assertEqual(self.parse(line).kind, ss.RECORD_IGNORED, line)

    def test_malformed_lines(self) -> None:
        for line in [
            "(1.000000) can0",
            "(1.000000) can0 123",
            "(x.000000) can0 123#",
            "(1.000000) can0 12#00",
            "(1.000000) can0 1234#00",
            "(1.000000) can0 800#00",
            "(1.000000) can0 123#0",
            "(1.000000) can0 123#GG",
            "(1.000000) can0 123#112233445566778899",
            "(1.000000) can0 123#R9",
            "(1.000000) can0 123#RX",
            "(1.000000) can0 123#11_E",
            "(1.000000) can0 C0000000#00",
            "(1.000000) can0 123#00:00#00",
        ]:
            self.assertEqual(self.parse(line).kind, ss.RECORD_MALFORMED, line)

    def test_raw_dlc_suffix_sends_eight_bytes(self) -> None:
        record = self.parse("(1.000000) can0 123#1122334455667788_E")
        self.assertEqual(record.frame, Frame.data_frame(0x123, bytes.fromhex("1122334455667788")))


class SlcanCodec(unittest.TestCase):
    def test_format_documented_examples(self) -> None:
        self.assertEqual(ss.format_slcan(Frame.data_frame(0x456, b"\x11\x22\x33")), b"t4563112233\r")
        self.assertEqual(ss.format_slcan(Frame.data_frame(0x12ABCDEF, b"\xaa\x55", True)),
                         b"T12ABCDEF2AA55\r")
        self.assertEqual(ss.format_slcan(Frame.remote_frame(0x123, 0)), b"r1230\r")
        self.assertEqual(ss.format_slcan(Frame.remote_frame(0x1ABCDEF0, 3, True)), b"R1ABCDEF03\r")

    def test_parse_documented_examples(self) -> None:
        self.assertEqual(ss.parse_slcan_frame("t4563112233"), Frame.data_frame(0x456, b"\x11\x22\x33"))
        self.assertEqual(ss.parse_slcan_frame("T12ABCDEF2AA55"),
                         Frame.data_frame(0x12ABCDEF, b"\xaa\x55", True))
        self.assertEqual(ss.parse_slcan_frame("r1230"), Frame.remote_frame(0x123, 0))
        self.assertEqual(ss.parse_slcan_frame("T1111222281122334455667788EA5F"),
                         Frame.data_frame(0x11112222, bytes.fromhex("1122334455667788"), True))

    def test_parse_tolerances(self) -> None:
        self.assertEqual(ss.parse_slcan_frame("t45631122aa"), Frame.data_frame(0x456, b"\x11\x22\xaa"))
        self.assertEqual(ss.parse_slcan_frame("r123"), Frame.remote_frame(0x123, 0))
        self.assertEqual(ss.parse_slcan_frame("R12345678"), Frame.remote_frame(0x12345678, 0, True))
        self.assertEqual(ss.parse_slcan_frame("t1230ea5f"), Frame.data_frame(0x123, b""))

    def test_parse_rejections(self) -> None:
        for text in ["", "x", "t12", "t123", "t8000", "T200000000", "t1239", "t12G0", "t12321", "t1232112",
                     "t123211223", "t1232GG22", "t1230EA60", "t1230GGGG", "r123211",
                     "T1111222281122334455667788EA5F0", "V1013", "F00"]:
            self.assertIsNone(ss.parse_slcan_frame(text), text)

    def test_round_trip(self) -> None:
        frames = [Frame.data_frame(i % 0x800, bytes(range(i % 9)), False) for i in range(0, 4000, 7)]
        frames += [Frame.data_frame((i * 2654435761) & 0x1FFFFFFF, bytes([i & 0xFF] * (i % 9)), True)
                   for i in range(500)]
        frames += [Frame.remote_frame(i, i % 9, i % 2 == 0) for i in range(100)]
        for frame in frames:
            line = ss.format_slcan(frame)
            self.assertEqual(ss.parse_slcan_frame(line[:-1].decode()), frame, line)

    def test_candump_output(self) -> None:
        self.assertEqual(ss.format_candump(T0 + 5, "can0", Frame.data_frame(0x123, b"\xde\xad")),
                         "(1700000000.000005) can0 123#DEAD\n")
        self.assertEqual(ss.format_candump(T0, "can0", Frame.data_frame(0x1ABCDEF0, b"", True)),
                         "(1700000000.000000) can0 1ABCDEF0#\n")
        self.assertEqual(ss.format_candump(1_500_000, "can0", Frame.remote_frame(0x7FF, 0)),
                         "(0000000001.500000) can0 7FF#R\n")
        self.assertEqual(ss.format_candump(1_500_000, "can0", Frame.remote_frame(0x7FF, 4)),
                         "(0000000001.500000) can0 7FF#R4\n")
        # The output parses back as the same frame.
        line = ss.format_candump(T0 + 42, "can0", Frame.data_frame(0x12345678, b"\x01\x02", True))
        self.assertEqual(ss.parse_candump_line(line).frame, Frame.data_frame(0x12345678, b"\x01\x02", True))


class ReplySplitting(unittest.TestCase):
    STREAM = b"\r\rt1230\r\aV1013\rT12ABCDEF2AA55\rxx\a"
    EXPECTED = [("", b"\r"), ("", b"\r"), ("t1230", b"\r"), ("", b"\a"), ("V1013", b"\r"),
                ("T12ABCDEF2AA55", b"\r"), ("xx", b"\a")]

    def test_every_split_gives_the_same_messages(self) -> None:
        for split in range(len(self.STREAM) + 1):
            splitter = ss.ReplySplitter()
            messages = splitter.feed(self.STREAM[:split]) + splitter.feed(self.STREAM[split:])
            self.assertEqual(messages, self.EXPECTED, split)
            self.assertEqual(splitter.pending, b"")

    def test_byte_by_byte(self) -> None:
        splitter = ss.ReplySplitter()
        messages = []
        for value in self.STREAM + b"t12":
            messages += splitter.feed(bytes((value,)))
        self.assertEqual(messages, self.EXPECTED)
        self.assertEqual(splitter.pending, b"t12")


# --- Sessions against a fake adapter ------------------------------------------------------------------


class FakeAdapter(threading.Thread):
    """An slcan adapter on a Unix socket, as the firmware should be: CR to commands and frames, and every
    received frame echoed back with its identifier + 1. `answer` can override the answer per line."""

    def __init__(self, path: str, answer: Optional[Callable[[str], bytes]] = None, delay_s: float = 0.0,
                 extra_output: bytes = b"") -> None:
        super().__init__(daemon=True)
        self.path = path
        self.answer = answer
        self.delay_s = delay_s
        self.extra_output = extra_output
        self.lines: List[str] = []
        self.ready = threading.Event()
        self._stop_event = threading.Event()

    def stop(self) -> None:
        self._stop_event.set()

    def run(self) -> None:
        time.sleep(self.delay_s)  # QEMU still starting: the socket does not exist yet
        server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        server.bind(self.path)
        server.listen(1)
        server.settimeout(5.0)
        self.ready.set()
        try:
            connection, _ = server.accept()
        except OSError:
            server.close()
            return
        connection.settimeout(0.05)
        pending = b""
        with connection:
            while not self._stop_event.is_set():
                try:
                    data = connection.recv(4096)
                except socket.timeout:
                    continue
                except OSError:
                    break
                if not data:
                    break
                pending += data
                while b"\r" in pending:
                    raw, pending = pending.split(b"\r", 1)
                    line = raw.decode()
                    self.lines.append(line)
                    try:
                        connection.sendall(self.respond(line))
                    except OSError:
                        break
        server.close()

    def respond(self, line: str) -> bytes:
        if self.answer is not None:
            return self.answer(line)
        reply = b"\r"
        frame = ss.parse_slcan_frame(line)
        if frame is not None:
            echoed = Frame(can_id=frame.can_id + 1, extended=frame.extended, rtr=frame.rtr, data=frame.data,
                           length=frame.length)
            reply += ss.format_slcan(echoed)
        if line == "O":
            reply += self.extra_output
        return reply


LOG = """\
# a comment line
(1700000000.000000) can0 100#0011223344556677
(1700000000.050000) can0 101#01
(1700000000.060000) can0 123##1112233
(1700000000.070000) can0 20000080#0000000000000000
(1700000000.080000) can0 102#R
(1700000000.100000) can0 12345678#AABB
(1700000000.110000) can0 1234#00
(1700000000.200000) can0 103#DEADBEEF
"""


class Sessions(unittest.TestCase):
    def setUp(self) -> None:
        self.directory = tempfile.TemporaryDirectory()
        self.addCleanup(self.directory.cleanup)
        self.socket_path = os.path.join(self.directory.name, "uart0.sock")
        self.log_path = os.path.join(self.directory.name, "in.log")
        self.out_path = os.path.join(self.directory.name, "out.log")
        with open(self.log_path, "w", encoding="ascii") as log:
            log.write(LOG)

    def start_adapter(self, **kwargs) -> FakeAdapter:
        adapter = FakeAdapter(self.socket_path, **kwargs)
        adapter.start()
        self.addCleanup(adapter.join, 2.0)
        self.addCleanup(adapter.stop)
        return adapter

    def run_stream(self, *extra: str) -> "tuple[int, str]":
        stderr = io.StringIO()
        arguments = ["--socket", self.socket_path, "--log", self.log_path, "--out", self.out_path,
                     "--connect-timeout", "3", "--answer-timeout", "1", *extra]
        with contextlib.redirect_stderr(stderr):
            status = ss.main(arguments)
        return status, stderr.getvalue()

    def test_a_session_streams_skips_and_records(self) -> None:
        adapter = self.start_adapter()
        started = time.monotonic()
        status, stderr = self.run_stream("--tail", "0.3")
        elapsed = time.monotonic() - started
        self.assertEqual(status, ss.EXIT_OK, stderr)

        self.assertEqual(adapter.lines, ["C", "S6", "O", "t10080011223344556677", "t101101", "r1020",
                                         "T123456782AABB", "t1034DEADBEEF"])
        self.assertIn("sent 5 frames, skipped 3 (fd 1, error 1, malformed 1), received 5, CR answers 5, "
                      "BEL answers 0, malformed returned lines 0", stderr)
        # Paced in real time: the last frame is 0.2 s into the log, then the 0.3 s tail.
        self.assertGreaterEqual(elapsed, 0.45)

        with open(self.out_path, encoding="ascii") as out:
            lines = out.read().splitlines()
        records = [ss.parse_candump_line(line) for line in lines]
        self.assertEqual([r.frame for r in records], [
            Frame.data_frame(0x101, bytes.fromhex("0011223344556677")),
            Frame.data_frame(0x102, b"\x01"),
            Frame.remote_frame(0x103, 0),
            Frame.data_frame(0x12345679, b"\xaa\xbb", True),
            Frame.data_frame(0x104, bytes.fromhex("DEADBEEF")),
        ])
        self.assertTrue(all(" can0 " in line for line in lines))
        # Echoes come back at once, so their host times track the log's: within 0.15 s each.
        for record, log_offset_us in zip(records, [0, 50_000, 80_000, 100_000, 200_000]):
            self.assertGreaterEqual(record.time_us, T0 + log_offset_us)
            self.assertLess(record.time_us, T0 + log_offset_us + 150_000)

    def test_speed_compresses_the_pacing(self) -> None:
        self.start_adapter()
        started = time.monotonic()
        status, stderr = self.run_stream("--speed", "20", "--tail", "0.1", "--bitrate", "8")
        self.assertEqual(status, ss.EXIT_OK, stderr)
        self.assertLess(time.monotonic() - started, 0.45)

    def test_waits_for_a_socket_that_appears_late(self) -> None:
        adapter = self.start_adapter(delay_s=0.4)
        status, stderr = self.run_stream("--speed", "50", "--tail", "0.1")
        self.assertEqual(status, ss.EXIT_OK, stderr)
        self.assertEqual(adapter.lines[:3], ["C", "S6", "O"])

    def test_no_adapter_fails_with_a_clear_message(self) -> None:
        stderr = io.StringIO()
        started = time.monotonic()
        with contextlib.redirect_stderr(stderr):
            status = ss.main(["--socket", self.socket_path, "--log", self.log_path, "--out", self.out_path,
                              "--connect-timeout", "0.3"])
        self.assertEqual(status, ss.EXIT_NO_CONNECTION)
        self.assertIn("cannot connect to", stderr.getvalue())
        self.assertIn("is QEMU running?", stderr.getvalue())
        self.assertLess(time.monotonic() - started, 2.0)

    def test_bel_to_open_fails_the_handshake(self) -> None:
        self.start_adapter(answer=lambda line: b"\a" if line == "O" else b"\r")
        status, stderr = self.run_stream()
        self.assertEqual(status, ss.EXIT_HANDSHAKE_FAILED)
        self.assertIn("the adapter answered BEL to 'O'", stderr)

    def test_silent_adapter_fails_the_handshake(self) -> None:
        self.start_adapter(answer=lambda line: b"")
        status, stderr = self.run_stream()
        self.assertEqual(status, ss.EXIT_HANDSHAKE_FAILED)
        self.assertIn("no answer to 'C'", stderr)

    def test_bel_to_frames_fails_the_session(self) -> None:
        self.start_adapter(answer=lambda line: b"\a" if line.startswith("t10") else b"\r")
        status, stderr = self.run_stream("--speed", "50", "--tail", "0.2")
        self.assertEqual(status, ss.EXIT_SESSION_FAILED)
        self.assertIn("BEL answers 3", stderr)
        self.assertIn("3 frame(s) answered BEL", stderr)

    def test_missing_answers_fail_the_session(self) -> None:
        self.start_adapter(answer=lambda line: b"" if line == "r1020" else b"\r")
        status, stderr = self.run_stream("--speed", "50", "--tail", "0.2")
        self.assertEqual(status, ss.EXIT_SESSION_FAILED)
        self.assertIn("1 frame(s) got no answer", stderr)

    def test_malformed_returned_lines_are_counted_and_fail(self) -> None:
        self.start_adapter(extra_output=b"t8000\rhello\rt12\a")
        status, stderr = self.run_stream("--speed", "50", "--tail", "0.2")
        self.assertEqual(status, ss.EXIT_SESSION_FAILED)
        self.assertIn("malformed returned lines 3", stderr)
        self.assertIn("'hello\\r'", stderr)

    def test_unreadable_log_and_bad_arguments(self) -> None:
        stderr = io.StringIO()
        with contextlib.redirect_stderr(stderr):
            status = ss.main(["--socket", self.socket_path, "--log", self.log_path + ".missing",
                              "--out", self.out_path])
        self.assertEqual(status, ss.EXIT_USAGE)
        self.assertIn("cannot read log", stderr.getvalue())
        for bad in (["--speed", "0"], ["--speed", "fast"], ["--tail", "-1"], ["--bitrate", "9"]):
            with contextlib.redirect_stderr(io.StringIO()), self.assertRaises(SystemExit) as raised:
                ss.main(["--socket", self.socket_path, "--log", self.log_path, "--out", self.out_path, *bad])
            self.assertEqual(raised.exception.code, ss.EXIT_USAGE, bad)


if __name__ == "__main__":
    unittest.main()
