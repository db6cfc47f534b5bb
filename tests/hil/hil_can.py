"""CAN helpers of the vcan HIL, written from the contract page alone (docs/can_interface.md), not from the
C++ codec, so that the host-side checks are an independent reading of the contract: candump log lines,
E2E Profile 1, and the few signals of the output frames the checks need."""

import re

# candump -L / -l line: (<sec>.<usec>) <iface> <id>#<hex data> (classical frames only here).
LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\s*$")


class Frame:
    __slots__ = ("time_us", "interface", "can_id", "data")

    def __init__(self, time_us, interface, can_id, data):
        self.time_us = time_us
        self.interface = interface
        self.can_id = can_id
        self.data = data

    def line(self, interface=None):
        return "(%010d.%06d) %s %03X#%s" % (self.time_us // 1000000, self.time_us % 1000000,
                                            interface or self.interface, self.can_id, self.data.hex().upper())


def parse_line(text):
    match = LINE.match(text.strip())
    if not match:
        return None
    seconds, micros, interface, can_id, data = match.groups()
    if len(data) % 2:
        return None
    return Frame(int(seconds) * 1000000 + int(micros), interface, int(can_id, 16), bytes.fromhex(data))


def read_log(path):
    with open(path) as log:
        return [frame for frame in map(parse_line, log) if frame is not None]


# E2E Profile 1 as docs/can_interface.md 3 fixes it: CRC-8 poly 0x1D, init 0, no reflection, xor-out 0, over
# [DataID low, DataID high, payload bytes 1..7]; DataID = CAN ID; counter in byte 1 bits 0..3, 0..14.
def crc8_1d(data, crc=0):
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def e2e_crc(can_id, data):
    return crc8_1d(bytes([can_id & 0xFF, (can_id >> 8) & 0xFF]) + bytes(data[1:8]))


def counter(data):
    return data[1] & 0x0F


def with_counter_and_crc(can_id, data, new_counter):
    payload = bytearray(data)
    payload[1] = (payload[1] & 0xF0) | new_counter
    payload[0] = e2e_crc(can_id, payload)
    return bytes(payload)


def self_test():
    """The published check values of docs/can_interface.md 3: a wrong CRC here would make every check
    meaningless."""
    assert crc8_1d(b"123456789") == 0x37
    assert e2e_crc(0x0123, bytes(8)) == 0xCC
    assert e2e_crc(0x0123, bytes([0, 1, 0, 0, 0, 0, 0, 0])) == 0x91


def intel_unsigned(data, start, length):
    """DBC Intel (@1) signal: start bit = LSB, bit b is bit b % 8 of byte b / 8."""
    value = int.from_bytes(bytes(data), "little")
    return (value >> start) & ((1 << length) - 1)


# Output frames (docs/can_interface.md 2.2) and their cycle times in microseconds.
ROAD_FRICTION, WHEEL_MU_LONG, WHEEL_MU_LAT, OPTIMAL_UTILIZATION, DIAGNOSTICS = 0x300, 0x301, 0x302, 0x303, 0x310
OUTPUT_CYCLES_US = {ROAD_FRICTION: 10000, WHEEL_MU_LONG: 20000, WHEEL_MU_LAT: 20000, OPTIMAL_UTILIZATION: 20000,
                    DIAGNOSTICS: 100000}
INPUT_IDS = {0x0B0: "WhlF", 0x0B1: "WhlR", 0x0C0: "VDY", 0x0D0: "SAS", 0x0E0: "PT", 0x0F0: "INS"}
STATUS_NAMES = {0: "Init", 1: "NotExcited", 2: "Converging", 3: "Valid", 4: "Degraded", 5: "Fault", 15: "SNA"}
STATUS_VALID = 3
MU_SNA = 2047


def road_friction(data):
    """(status, mu_peak or None) of MUE_RoadFriction."""
    raw_mu = intel_unsigned(data, 16, 11)
    return intel_unsigned(data, 12, 4), (None if raw_mu == MU_SNA else raw_mu * 0.001)


# MUE_Diagnostics: MUE_Rx_<frame> at 16 + 2 * i, 0 OK, 1 timeout, 2 E2E error, 3 invalid content.
RX_CODES = {0: "ok", 1: "timeout", 2: "e2e", 3: "invalid"}
RX_FIELDS = ["WhlF", "WhlR", "VDY", "SAS", "PT", "INS"]


def diagnostics_codes(data):
    return {name: intel_unsigned(data, 16 + 2 * i, 2) for i, name in enumerate(RX_FIELDS)}
