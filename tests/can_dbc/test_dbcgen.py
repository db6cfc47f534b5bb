#!/usr/bin/env python3
"""Behaviour of can_dbc/dbcgen/dbcgen.py as a command: what it refuses (exit 1 with
`<file>:<line>: error: <reason>`), what it accepts (CRLF, cp1252) and that it is deterministic.

Run by ctest as: test_dbcgen.py --dbcgen <path/to/dbcgen.py> --dbc-dir <tests/can_dbc/dbc>
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import unittest

DBCGEN = ""
DBC_DIR = ""

HEADER = 'VERSION ""\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\nBS_:\n\nBU_: ECU Other\n\n'


def line_of(text: str, needle: str) -> int:
    index = text.index(needle)
    return text.count("\n", 0, index) + 1


class GeneratorRun:
    def __init__(self, returncode: int, stderr: str, header: bytes | None) -> None:
        self.returncode = returncode
        self.stderr = stderr
        self.header = header


def run_dbcgen(dbc: bytes, name: str = "input.dbc", namespace: str = "mu::t") -> GeneratorRun:
    with tempfile.TemporaryDirectory() as directory:
        dbc_path = os.path.join(directory, name)
        out_path = os.path.join(directory, "out", "codec.hpp")
        with open(dbc_path, "wb") as handle:
            handle.write(dbc)
        result = subprocess.run([sys.executable, DBCGEN, "--namespace", namespace, "--output", out_path, dbc_path],
                                capture_output=True, check=False)
        header = None
        if os.path.exists(out_path):
            with open(out_path, "rb") as handle:
                header = handle.read()
        # Messages name the path as given; make them comparable.
        stderr = result.stderr.decode("utf-8").replace(dbc_path, name)
        return GeneratorRun(result.returncode, stderr, header)


class RefusalTestCase(unittest.TestCase):
    def assert_refused(self, body: str, needle: str, reason_pattern: str) -> None:
        """body follows HEADER; needle marks the line the error must name."""
        text = HEADER + body
        run = run_dbcgen(text.encode("cp1252"))
        expected_line = line_of(text, needle)
        self.assertEqual(run.returncode, 1, f"not refused; stderr: {run.stderr}")
        self.assertIsNone(run.header, "no header may be written for a refused DBC")
        lines = run.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, run.stderr)
        match = re.fullmatch(r"input\.dbc:(\d+): error: (.+)", lines[0])
        self.assertIsNotNone(match, f"not '<file>:<line>: error: <reason>': {lines[0]}")
        self.assertEqual(int(match.group(1)), expected_line, lines[0])
        self.assertRegex(match.group(2), reason_pattern)


class SyntaxErrors(RefusalTestCase):
    def test_missing_colon_after_message_name(self) -> None:
        self.assert_refused('BO_ 100 Msg 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n',
                            "BO_ 100", r"expected ':' after the message name, found '8'")

    def test_bad_byte_order(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@2+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"byte order 0 \(Motorola\) or 1 \(Intel\), found '2'")

    def test_missing_sign(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1 (1,0) [0|0] "" Other\n',
                            "SG_ A", r"expected the sign '\+' \(unsigned\) or '-' \(signed\)")

    def test_missing_pipe_in_range(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0 10] "" Other\n',
                            "SG_ A", r"expected '\|' between minimum and maximum, found '10'")

    def test_missing_semicolon(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n\n'
                            'VAL_ 100 A 0 "off" 1 "on"\nCM_ BO_ 100 "x";\n',
                            "CM_ BO_", r"expected a raw value or ';' in VAL_, found 'CM_'")

    def test_unterminated_string(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n\nCM_ BO_ 100 "open\n\n',
                            "CM_ BO_", r"unterminated string")

    def test_unknown_section(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n\nFOO_ 1 2;\n', "FOO_", r"expected a section keyword")

    def test_non_integer_start_bit(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 1.5|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"expected the start bit \(an integer\), found '1.5'")

    def test_signal_outside_message(self) -> None:
        self.assert_refused('CM_ "x";\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n', "SG_ A", r"SG_ outside a message")

    def test_unknown_attribute_type(self) -> None:
        self.assert_refused('BA_DEF_ BO_ "X" NUMBER 0 1;\n', 'BA_DEF_ BO_ "X"', r"attribute type INT, HEX, FLOAT, STRING or ENUM")


class LayoutErrors(RefusalTestCase):
    def test_overlap_intel(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ B : 7|4@1+ (1,0) [0|0] "" Other\n',
                            "SG_ B", r"signal 'B' overlaps signal 'A' \(line \d+\) in message 'Msg'")

    def test_overlap_motorola_against_intel_in_network_numbering(self) -> None:
        # Motorola 15|4 covers bits 15..12 of byte 1; Intel 12|1 is bit 12.
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 15|4@0+ (1,0) [0|0] "" Other\n'
                            ' SG_ B : 12|1@1+ (1,0) [0|0] "" Other\n', "SG_ B", r"'B' overlaps signal 'A'")

    def test_adjacent_motorola_signals_do_not_overlap(self) -> None:
        # Honda WHEEL_SPEEDS packing (docs/background.md 2.2, the Honda pitfall): FL 7|15@0+, FR 8|15@0+.
        run = run_dbcgen((HEADER + 'BO_ 100 Msg: 8 ECU\n SG_ FL : 7|15@0+ (1,0) [0|0] "" Other\n'
                          ' SG_ FR : 8|15@0+ (1,0) [0|0] "" Other\n').encode())
        self.assertEqual(run.returncode, 0, run.stderr)

    def test_mux_signals_of_different_values_may_overlap(self) -> None:
        run = run_dbcgen((HEADER + 'BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                          ' SG_ A m1 : 8|8@1+ (1,0) [0|0] "" Other\n SG_ B m2 : 8|16@1+ (1,0) [0|0] "" Other\n')
                         .encode())
        self.assertEqual(run.returncode, 0, run.stderr)

    def test_mux_signal_overlapping_the_switch(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ A m1 : 4|8@1+ (1,0) [0|0] "" Other\n', "SG_ A", r"'A' overlaps signal 'S'")

    def test_mux_signal_overlapping_a_plain_signal(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ P : 16|8@1+ (1,0) [0|0] "" Other\n SG_ A m1 : 20|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"'A' overlaps signal 'P'")

    def test_mux_signals_of_the_same_value_overlapping(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ A m1 : 8|8@1+ (1,0) [0|0] "" Other\n SG_ B m1 : 15|2@1+ (1,0) [0|0] "" Other\n',
                            "SG_ B", r"'B' overlaps signal 'A'")

    def test_intel_beyond_dlc(self) -> None:
        self.assert_refused('BO_ 100 Msg: 2 ECU\n SG_ A : 12|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"'A' \(12\|8 Intel\) extends beyond the 2-byte payload of message 'Msg'")

    def test_motorola_beyond_dlc(self) -> None:
        # 7|16@0+ needs bytes 0 and 1; one byte is too short.
        self.assert_refused('BO_ 100 Msg: 1 ECU\n SG_ A : 7|16@0+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"extends beyond the 1-byte payload")

    def test_motorola_fitting_exactly(self) -> None:
        run = run_dbcgen((HEADER + 'BO_ 100 Msg: 2 ECU\n SG_ A : 7|16@0+ (1,0) [0|0] "" Other\n').encode())
        self.assertEqual(run.returncode, 0, run.stderr)

    def test_zero_length(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|0@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"bit length 0 is outside 1\.\.64")

    def test_length_above_64(self) -> None:
        self.assert_refused('BO_ 100 Msg: 16 ECU\n SG_ A : 0|65@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"bit length 65 is outside 1\.\.64")

    def test_float32_with_wrong_length(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|16@1- (1,0) [0|0] "" Other\n\n'
                            'SIG_VALTYPE_ 100 A : 1;\n', "SIG_VALTYPE_", r"float32\) needs a 32-bit signal, it has 16")

    def test_float64_with_wrong_length(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|32@1- (1,0) [0|0] "" Other\n\n'
                            'SIG_VALTYPE_ 100 A : 2;\n', "SIG_VALTYPE_", r"float64\) needs a 64-bit signal")

    def test_payload_above_64_bytes(self) -> None:
        self.assert_refused('BO_ 100 Msg: 65 ECU\n', "BO_ 100", r"length 65 is outside 0\.\.64 bytes")

    def test_standard_id_above_0x7ff(self) -> None:
        self.assert_refused('BO_ 2048 Msg: 8 ECU\n', "BO_ 2048", r"standard ID 0x800 exceeds 0x7FF")

    def test_zero_factor(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (0,0) [0|0] "" Other\n', "SG_ A", r"factor 0")

    def test_range_without_raw_value(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [300|400] "" Other\n',
                            "SG_ A", r"leaves no encodable raw value in its 8-bit field")

    def test_val_outside_bit_width(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|4@1+ (1,0) [0|0] "" Other\n\n'
                            'VAL_ 100 A 16 "SNA" ;\n', "VAL_", r"VAL_ value 16 does not fit signal 'A' \(0\.\.15\)")

    def test_extended_mux_is_refused_clearly(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ T m1M : 8|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ T", r"extended multiplexing \('m1M'.*\) is not supported")

    def test_second_switch_is_refused(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ S M : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ T M : 8|8@1+ (1,0) [0|0] "" Other\n', "SG_ T", r"second multiplexer switch 'T'")

    def test_muxed_signal_without_switch(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A m3 : 0|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ A", r"multiplexed \(m3\) but message 'Msg' has no multiplexer switch")


class DuplicateErrors(RefusalTestCase):
    def test_duplicate_message_id(self) -> None:
        self.assert_refused('BO_ 100 A: 8 ECU\n\nBO_ 100 B: 8 ECU\n', "BO_ 100 B",
                            r"message ID 100 of 'B' is already used by 'A'")

    def test_duplicate_message_name(self) -> None:
        self.assert_refused('BO_ 100 A: 8 ECU\n\nBO_ 101 A: 8 ECU\n', "BO_ 101", r"message name 'A' is already used")

    def test_duplicate_signal_name(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n'
                            ' SG_ A : 8|8@1+ (1,0) [0|0] "" Other\n', " SG_ A : 8",
                            r"signal name 'A' appears twice in message 'Msg'")

    def test_same_frame_through_vframeformat(self) -> None:
        body = ('BO_ 2147483904 A: 8 ECU\n\nBO_ 256 B: 8 ECU\n\n'
                'BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN";\nBA_ "VFrameFormat" BO_ 256 1;\n')
        self.assert_refused(body, "BO_ 256", r"'B' has the same frame ID as 'A'")


class ReferenceErrors(RefusalTestCase):
    BODY = 'BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n\n'

    def test_val_unknown_message(self) -> None:
        self.assert_refused(self.BODY + 'VAL_ 101 A 0 "off" ;\n', "VAL_", r"VAL_ refers to unknown message ID 101")

    def test_val_unknown_signal(self) -> None:
        self.assert_refused(self.BODY + 'VAL_ 100 B 0 "off" ;\n', "VAL_",
                            r"VAL_ refers to unknown signal 'B' in message 'Msg'")

    def test_val_unknown_table(self) -> None:
        self.assert_refused(self.BODY + 'VAL_ 100 A NoSuchTable ;\n', "VAL_", r"unknown value table 'NoSuchTable'")

    def test_ba_unknown_message(self) -> None:
        self.assert_refused(self.BODY + 'BA_DEF_ BO_ "GenMsgCycleTime" INT 0 1000;\nBA_ "GenMsgCycleTime" BO_ 7 10;\n',
                            'BA_ "Gen', r"BA_ refers to unknown message ID 7")

    def test_ba_unknown_signal(self) -> None:
        self.assert_refused(self.BODY + 'BA_DEF_ SG_ "GenSigStartValue" INT 0 1000;\n'
                            'BA_ "GenSigStartValue" SG_ 100 Z 1;\n', 'BA_ "Gen', r"unknown signal 'Z'")

    def test_ba_undefined_attribute(self) -> None:
        self.assert_refused(self.BODY + 'BA_ "GenMsgCycleTime" BO_ 100 10;\n', 'BA_ "Gen',
                            r"attribute \"GenMsgCycleTime\" that no BA_DEF_ defines")

    def test_ba_wrong_object_type(self) -> None:
        self.assert_refused(self.BODY + 'BA_DEF_ SG_ "X" INT 0 10;\nBA_ "X" BO_ 100 1;\n', 'BA_ "X"',
                            r"defined for SG_ but set on BO_")

    def test_cm_unknown_message(self) -> None:
        self.assert_refused(self.BODY + 'CM_ BO_ 55 "comment";\n', "CM_ BO_", r"CM_ refers to unknown message ID 55")

    def test_cm_unknown_signal(self) -> None:
        self.assert_refused(self.BODY + 'CM_ SG_ 100 Nope "comment";\n', "CM_ SG_", r"CM_ refers to unknown signal 'Nope'")

    def test_cm_unknown_node(self) -> None:
        self.assert_refused(self.BODY + 'CM_ BU_ Ghost "comment";\n', "CM_ BU_", r"unknown node 'Ghost'")

    def test_sig_valtype_unknown_signal(self) -> None:
        self.assert_refused(self.BODY + 'SIG_VALTYPE_ 100 Q : 1;\n', "SIG_VALTYPE_", r"unknown signal 'Q'")

    def test_e2e_data_id_beyond_16_bits(self) -> None:
        self.assert_refused(self.BODY + 'BA_DEF_ BO_ "E2E_DataID" HEX 0 100000;\nBA_ "E2E_DataID" BO_ 100 70000;\n',
                            'BA_ "E2E', r"E2E_DataID 70000 of 'Msg' is not an integer in 0\.\.65535")

    def test_start_value_beyond_the_bit_width(self) -> None:
        self.assert_refused(self.BODY + 'BA_DEF_ SG_ "GenSigStartValue" INT 0 1000;\n'
                            'BA_ "GenSigStartValue" SG_ 100 A 256;\n', 'BA_ "GenSig',
                            r"GenSigStartValue 256 of 'A' is not a raw value of its 8-bit field")

    def test_vframeformat_contradicting_bit_31(self) -> None:
        self.assert_refused('BO_ 2147483748 Msg: 8 ECU\n\nBA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN";\n'
                            'BA_ "VFrameFormat" BO_ 2147483748 0;\n', 'BA_ "VFrame', r"contradicts the extended-frame bit")


class NameErrors(RefusalTestCase):
    def test_signal_named_like_a_keyword(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ int : 0|8@1+ (1,0) [0|0] "" Other\n',
                            "SG_ int", r"signal name in message 'Msg' 'int' is a C\+\+ keyword")

    def test_message_named_like_a_keyword(self) -> None:
        self.assert_refused('BO_ 100 class: 8 ECU\n', "BO_ 100", r"message name 'class' is a C\+\+ keyword")

    def test_signal_named_like_a_generated_member(self) -> None:
        for member in ("kName", "Raw", "pack", "unpack", "init", "for_each_signal", "encode", "Choice", "raw_type"):
            with self.subTest(member=member):
                self.assert_refused(f'BO_ 100 Msg: 8 ECU\n SG_ {member} : 0|8@1+ (1,0) [0|0] "" Other\n',
                                    f"SG_ {member}", r"clashes with a name the generated code uses")

    def test_signal_named_like_its_message(self) -> None:
        self.assert_refused('BO_ 100 Msg: 8 ECU\n SG_ Msg : 0|8@1+ (1,0) [0|0] "" Other\n', "SG_ Msg",
                            r"clashes with a name the generated code uses")

    def test_message_named_std(self) -> None:
        self.assert_refused('BO_ 100 std: 8 ECU\n', "BO_ 100", r"'std' clashes")

    def test_reserved_identifier(self) -> None:
        self.assert_refused('BO_ 100 _Msg: 8 ECU\n', "BO_ 100", r"reserved for the C\+\+ implementation")


class Acceptance(unittest.TestCase):
    def _dbc_bytes(self, name: str) -> bytes:
        with open(os.path.join(DBC_DIR, name), "rb") as handle:
            return handle.read()

    def test_test_dbcs_really_have_crlf_and_cp1252(self) -> None:
        # Guards .gitattributes: a checkout that rewrote line ends would silently weaken the tests.
        for name in ("features.dbc", "padding_bit_order.dbc", "signed.dbc"):
            self.assertIn(b"\r\n", self._dbc_bytes(name), name)
        self.assertIn(b'"\xb0/s"', self._dbc_bytes("features.dbc"))

    def test_crlf_cp1252_input_is_accepted_and_decoded(self) -> None:
        run = run_dbcgen(self._dbc_bytes("features.dbc"), "features.dbc")
        self.assertEqual(run.returncode, 0, run.stderr)
        header = run.header.decode("utf-8")
        self.assertIn('kUnit = "\\302\\260/s"', header)  # UTF-8 of U+00B0 as octal escapes
        self.assertIn('"\u00b0/s"', header, "comments carry the unit readably")
        self.assertNotIn("\r", header)

    def test_lf_and_crlf_give_the_same_header(self) -> None:
        crlf = self._dbc_bytes("features.dbc")
        lf = crlf.replace(b"\r\n", b"\n")
        self.assertEqual(run_dbcgen(crlf, "features.dbc").header, run_dbcgen(lf, "features.dbc").header)

    def test_generation_is_deterministic(self) -> None:
        for name in sorted(os.listdir(DBC_DIR)):
            with self.subTest(dbc=name):
                first = run_dbcgen(self._dbc_bytes(name), name)
                second = run_dbcgen(self._dbc_bytes(name), name)
                self.assertEqual(first.returncode, 0, first.stderr)
                self.assertEqual(first.header, second.header)

    def test_header_comments_carry_unit_range_and_comment(self) -> None:
        header = run_dbcgen(self._dbc_bytes("features.dbc"), "features.dbc").header.decode("utf-8")
        self.assertIn('// WhlSpd_FL: 16|16@1+ (0.01,0) [0|655.34] "km/h", raw 0..65534', header)
        self.assertIn("// Circumferential speed;\n  // second line with a \"quote\"", header)
        self.assertIn("// Front wheel speeds.", header)
        self.assertIn("#pragma once  // Generated by dbcgen.py from features.dbc; do not edit.", header)
        self.assertNotIn("Orphan", header, "VECTOR__INDEPENDENT_SIG_MSG is not a frame")

    def test_float_typed_attributes_with_whole_values(self) -> None:
        text = HEADER + ('BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "" Other\n\n'
                         'BA_DEF_ SG_ "GenSigStartValue" FLOAT 0 100;\nBA_DEF_ BO_ "GenMsgCycleTime" FLOAT 0 1000;\n'
                         'BA_ "GenSigStartValue" SG_ 100 A 7;\nBA_ "GenMsgCycleTime" BO_ 100 20.0;\n')
        run = run_dbcgen(text.encode())
        self.assertEqual(run.returncode, 0, run.stderr)
        header = run.header.decode()
        self.assertIn("raw.A = 7u;", header)
        self.assertIn("kCycleTimeMs = 20u;", header)

    def test_utf8_bom_is_read_as_utf8(self) -> None:
        text = HEADER + 'BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "\u00b0C" Other\n'
        run = run_dbcgen(b"\xef\xbb\xbf" + text.encode("utf-8"))
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn('kUnit = "\\302\\260C"', run.header.decode("utf-8"))

    def test_undefined_cp1252_bytes_fall_back_to_latin1(self) -> None:
        text = HEADER.encode() + b'BO_ 100 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] "\x81" Other\n'
        run = run_dbcgen(text)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn('kUnit = "\\302\\201"', run.header.decode("utf-8"))

    def test_unreadable_file(self) -> None:
        result = subprocess.run([sys.executable, DBCGEN, "--namespace", "a", "--output", os.devnull,
                                 "/nonexistent/x.dbc"], capture_output=True, check=False)
        self.assertEqual(result.returncode, 1)
        self.assertRegex(result.stderr.decode(), r"^/nonexistent/x\.dbc:0: error: cannot read the file")

    def test_bad_namespace(self) -> None:
        run = run_dbcgen(HEADER.encode(), namespace="mu::signed")
        self.assertEqual(run.returncode, 1)
        self.assertIn("'signed' is not a usable C++ namespace name", run.stderr)


def main() -> None:
    global DBCGEN, DBC_DIR
    parser = argparse.ArgumentParser()
    parser.add_argument("--dbcgen", required=True)
    parser.add_argument("--dbc-dir", required=True)
    args, rest = parser.parse_known_args()
    DBCGEN, DBC_DIR = args.dbcgen, args.dbc_dir
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
