"""can_dbc/mu_ecu.dbc against the contract page tests/contract/data/can_matrix.md and the independent
conformance vectors.

Paths come from MU_DBC, MU_MATRIX and MU_VECTORS (set by ctest); the defaults are the repository layout.
"""

from __future__ import annotations

import os
import re
import unittest
from pathlib import Path

import contract_compare
import dbc_reader
import matrix_spec
import vector_oracle

_HERE = Path(__file__).resolve().parent
DBC_PATH = Path(os.environ.get("MU_DBC", _HERE / "../../../can_dbc/mu_ecu.dbc"))
MATRIX_PATH = Path(os.environ.get("MU_MATRIX", _HERE / "../data/can_matrix.md"))
VECTORS_PATH = Path(os.environ.get("MU_VECTORS", _HERE / "../data/can_matrix_vectors.tsv"))
# The customer's originals of the data/ copies, in a folder beside the project root: present for developers
# and CI, absent in a plain clone (DataCopyTest is then skipped).
SHARED_PATH = Path(os.environ.get("MU_SHARED", _HERE / "../../../../shared"))


def read_text(path: Path) -> str:
    # DBC files are cp1252 by convention (docs/background.md 2.1); Latin-1 never fails and keeps ASCII intact.
    return path.read_bytes().decode("latin-1")


DBC_TEXT = read_text(DBC_PATH)
MATRIX_TEXT = read_text(MATRIX_PATH)


def differences(dbc_text: str = DBC_TEXT, matrix_text: str = MATRIX_TEXT):
    return contract_compare.compare(matrix_spec.parse_matrix(matrix_text), dbc_reader.parse_dbc(dbc_text))


class MatrixReaderTest(unittest.TestCase):
    """The matrix reader against facts read off the page by hand, so the reference itself is checked."""

    @classmethod
    def setUpClass(cls):
        cls.matrix = matrix_spec.parse_matrix(MATRIX_TEXT)

    def sig(self, frame, name):
        return self.matrix.frames[frame].signals[name]

    def test_all_frames_with_ids_and_cycles(self):
        expected = {"ESC_WheelSpeeds_F": (0x0B0, 10), "ESC_WheelSpeeds_R": (0x0B1, 10),
                    "ESC_VehicleDynamics": (0x0C0, 10), "SAS_SteeringWheel": (0x0D0, 10),
                    "PT_WheelTorques": (0x0E0, 10), "INS_Velocity": (0x0F0, 10), "MUE_RoadFriction": (0x300, 10),
                    "MUE_WheelMuLong": (0x301, 20), "MUE_WheelMuLat": (0x302, 20),
                    "MUE_OptimalUtilization": (0x303, 20), "MUE_Diagnostics": (0x310, 100)}
        got = {n: (f.frame_id, f.cycle_ms) for n, f in self.matrix.frames.items()}
        self.assertEqual(got, expected)

    def test_signal_counts_per_frame_include_crc_and_counter(self):
        counts = {n: len(f.signals) for n, f in self.matrix.frames.items()}
        self.assertEqual(counts, {"ESC_WheelSpeeds_F": 8, "ESC_WheelSpeeds_R": 8, "ESC_VehicleDynamics": 8,
                                  "SAS_SteeringWheel": 6, "PT_WheelTorques": 7, "INS_Velocity": 5,
                                  "MUE_RoadFriction": 9, "MUE_WheelMuLong": 6, "MUE_WheelMuLat": 6,
                                  "MUE_OptimalUtilization": 8, "MUE_Diagnostics": 12})

    def test_abbreviated_specs_inherit_from_the_first_of_their_list(self):
        rr = self.sig("PT_WheelTorques", "WhlTq_RR")
        self.assertEqual((rr.start, rr.length, rr.signed, rr.factor, rr.unit, rr.sna), (52, 12, True, 2.0, "Nm", -2048))
        fr = self.sig("MUE_WheelMuLong", "MUE_MuX_FR")
        self.assertEqual((fr.order, fr.factor, fr.sna), ("intel", 0.001, 4095))
        self.assertIn("MUE_OptSlip_RR", self.matrix.frames["MUE_OptimalUtilization"].signals)
        self.assertEqual(self.sig("MUE_OptimalUtilization", "MUE_OptSlip_RR").start, 40)

    def test_same_layout_frames_copy_scaling_and_sna(self):
        rl = self.sig("ESC_WheelSpeeds_R", "WhlSpd_RL")
        self.assertEqual((rl.start, rl.length, rl.factor, rl.unit, rl.sna), (16, 16, 0.01, "km/h", 65535))
        self.assertEqual(self.sig("ESC_WheelSpeeds_R", "WhlDir_RR").sna, 3)
        muy = self.sig("MUE_WheelMuLat", "MUE_MuY_RR")
        self.assertEqual((muy.start, muy.factor, muy.sna, muy.maximum), (52, 0.001, 4095, 4.094))

    def test_e2e_signals_follow_the_byte_order(self):
        vdy = self.matrix.frames["ESC_VehicleDynamics"]
        self.assertEqual((vdy.signals["VDY_CRC"].start, vdy.signals["VDY_Counter"].start), (7, 11))
        self.assertEqual(self.matrix.counter_names["SAS_SteeringWheel"], "SAS_SteeringWheel_Counter")
        counter = self.sig("SAS_SteeringWheel", "SAS_SteeringWheel_Counter")
        self.assertEqual((counter.start, counter.length, counter.maximum), (8, 4, 14.0))

    def test_enumerations_and_qualities(self):
        status = self.sig("MUE_RoadFriction", "MUE_Status")
        self.assertEqual((sorted(status.codes), status.sna, status.maximum), ([0, 1, 2, 3, 4, 5], 15, 5.0))
        self.assertEqual(sorted(self.sig("MUE_Diagnostics", "MUE_Rx_INS").codes), [0, 1, 2, 3])
        self.assertEqual(sorted(self.sig("INS_Velocity", "INS_Qf").codes), [0, 1, 2, 3])
        self.assertEqual(sorted(self.sig("ESC_VehicleDynamics", "VDY_LongAccel_QBit").codes), [1])

    def test_valid_range_excludes_the_sna_code(self):
        yaw = self.sig("ESC_VehicleDynamics", "VDY_YawRate")
        self.assertAlmostEqual(yaw.minimum, -163.84)
        self.assertAlmostEqual(yaw.maximum, 163.83)
        tq = self.sig("PT_WheelTorques", "WhlTq_FL")
        self.assertEqual((tq.minimum, tq.maximum), (-4094.0, 4094.0))

    def test_a_same_layout_frame_that_does_not_match_its_reference_is_an_error(self):
        moved = MATRIX_TEXT.replace("`WhlSpd_FL 16|16@1+ (0.01,0) km/h`", "`WhlSpd_FL 17|16@1+ (0.01,0) km/h`")
        self.assertNotEqual(moved, MATRIX_TEXT)
        with self.assertRaisesRegex(matrix_spec.MatrixError, "ESC_WheelSpeeds_R.WhlSpd_RL"):
            matrix_spec.parse_matrix(moved)

    def test_a_spec_it_cannot_read_is_an_error(self):
        broken = MATRIX_TEXT.replace("`SAS_Speed 32|16@1- (0.1,0) deg/s`", "`SAS_Speed 32|16@2- (0.1,0) deg/s`")
        self.assertNotEqual(broken, MATRIX_TEXT)
        with self.assertRaises(matrix_spec.MatrixError):
            matrix_spec.parse_matrix(broken)


class DbcMatchesMatrixTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.matrix = matrix_spec.parse_matrix(MATRIX_TEXT)
        cls.dbc = dbc_reader.parse_dbc(DBC_TEXT)

    def test_no_difference_to_the_matrix(self):
        self.assertEqual(contract_compare.compare(self.matrix, self.dbc), [])

    def test_no_overlap_and_inside_the_payload(self):
        for frame in self.dbc.frames.values():
            self.assertEqual(contract_compare.layout_problems(frame), [], frame.name)

    def test_every_frame_and_signal_has_a_comment_with_its_unit(self):
        self.assertEqual(self.dbc.comments_missing, [])
        for frame in self.dbc.frames.values():
            for sig in frame.signals.values():
                if sig.unit:
                    self.assertIn(f"[{sig.unit}]", sig.comment, f"{frame.name}.{sig.name}")

    def test_start_values_are_sna_where_there_is_one(self):
        for frame in self.dbc.frames.values():
            for sig in frame.signals.values():
                expected = sig.sna if sig.sna is not None else 0
                self.assertEqual(sig.start_value, expected, f"{frame.name}.{sig.name}")

    def test_sna_text_is_exactly_sna(self):
        for line in DBC_TEXT.splitlines():
            if line.startswith("VAL_ "):
                for text in re.findall(r"\"([^\"]*)\"", line):
                    if text.upper() == "SNA":
                        self.assertEqual(text, "SNA", line)

    def test_conformance_vectors_encode_with_the_dbc_layout(self):
        # The Python oracle itself must reproduce the published CRC facts before it judges the DBC.
        self.assertEqual(vector_oracle.crc8_0x1d(b"123456789"), 0x37)
        self.assertEqual(vector_oracle.p1_crc(0x0123, bytes(8)), 0xCC)
        self.assertEqual(vector_oracle.p1_crc(0x0123, bytes([0, 1, 0, 0, 0, 0, 0, 0])), 0x91)
        rows = vector_oracle.read_vectors(read_text(VECTORS_PATH))
        self.assertEqual({r.message for r in rows}, set(self.dbc.frames), "every frame has a vector")
        for row in rows:
            with self.subTest(message=row.message, counter=row.counter):
                frame = self.dbc.frames[row.message]
                self.assertEqual(frame.frame_id, row.can_id)
                payload = vector_oracle.encode(frame, row, self.matrix.crc_names[row.message],
                                               self.matrix.counter_names[row.message])
                self.assertEqual(payload.hex().upper(), row.payload.hex().upper())


class DataCopyTest(unittest.TestCase):
    """The project tests against its own copies of the contract; they must not drift from the originals."""

    def check_copy(self, copy: Path, original: Path):
        if not original.exists():
            self.skipTest(f"{original} not present: cannot compare the copy {copy.name}")
        self.assertEqual(copy.read_bytes(), original.read_bytes(), f"{copy} differs from {original}: re-copy it")

    def test_matrix_copy_is_current(self):
        self.check_copy(MATRIX_PATH, SHARED_PATH / "docs/can_matrix.md")

    def test_vectors_copy_is_current(self):
        self.check_copy(VECTORS_PATH, SHARED_PATH / "vectors/can_matrix_vectors.tsv")


class ComparisonCanFailTest(unittest.TestCase):
    """Each mutation changes one field of a copy of the DBC (or of the matrix) in memory; the comparison must
    report exactly that frame/signal and field."""

    DBC_MUTATIONS = [
        ("start", " SG_ WhlSpd_FR : 32|16@1+", " SG_ WhlSpd_FR : 33|16@1+", "ESC_WheelSpeeds_F.WhlSpd_FR: start"),
        ("length", " SG_ MUE_MuPeak : 16|11@1+", " SG_ MUE_MuPeak : 16|10@1+", "MUE_RoadFriction.MUE_MuPeak: length"),
        ("order", " SG_ VDY_YawRate : 23|16@0-", " SG_ VDY_YawRate : 23|16@1-", "VDY_YawRate: order"),
        ("sign", " SG_ SAS_Angle : 16|16@1-", " SG_ SAS_Angle : 16|16@1+", "SAS_SteeringWheel.SAS_Angle: signed"),
        ("factor", "VDY_LatAccel : 39|16@0- (0.001,0)", "VDY_LatAccel : 39|16@0- (0.01,0)", "VDY_LatAccel: factor"),
        ("offset", "INS_Vx : 16|16@1- (0.01,0)", "INS_Vx : 16|16@1- (0.01,-1)", "INS_Velocity.INS_Vx: offset"),
        ("maximum", "WhlSpd_RR : 32|16@1+ (0.01,0) [0|655.34]", "WhlSpd_RR : 32|16@1+ (0.01,0) [0|655.35]",
         "WhlSpd_RR: maximum"),
        ("minimum", "MUE_Status : 12|4@1+ (1,0) [0|5]", "MUE_Status : 12|4@1+ (1,0) [1|5]", "MUE_Status: minimum"),
        ("unit", '(2,0) [-4094|4094] "Nm" MUE\n SG_ WhlTq_RL', '(2,0) [-4094|4094] "N" MUE\n SG_ WhlTq_RL',
         "PT_WheelTorques.WhlTq_FR: unit"),
        ("sna code", 'VAL_ 240 INS_Vy 32767 "SNA"', 'VAL_ 240 INS_Vy 32766 "SNA"', "INS_Velocity.INS_Vy: sna"),
        ("sna removed", 'VAL_ 771 MUE_MuYOpt 255 "SNA" ;\n', "", "MUE_MuYOpt: sna"),
        ("enum code", ' 1 "DryAsphalt"', "", "MUE_RoadFriction.MUE_RoadClass: codes [1]"),
        ("missing signal", " SG_ WhlDir_RR : 50|2@1+ (1,0) [0|2] \"\" MUE\n", "",
         "ESC_WheelSpeeds_R.WhlDir_RR: missing"),
        ("extra signal", " SG_ MUE_StepTimeMax :",
         " SG_ MUE_Spare : 64|0@1+ (1,0) [0|0] \"\" Vector__XXX\n SG_ MUE_StepTimeMax :",
         "MUE_Diagnostics.MUE_Spare: extra"),
        ("receiver", " SG_ SAS_Qf : 12|2@1+ (1,0) [0|3] \"\" MUE", " SG_ SAS_Qf : 12|2@1+ (1,0) [0|3] \"\" ESC",
         "SAS_SteeringWheel.SAS_Qf: receivers"),
        ("frame id", "BO_ 208 SAS_SteeringWheel", "BO_ 209 SAS_SteeringWheel", "SAS_SteeringWheel: frame_id"),
        ("dlc", "BO_ 784 MUE_Diagnostics: 8 MUE", "BO_ 784 MUE_Diagnostics: 7 MUE", "MUE_Diagnostics: dlc"),
        ("sender", "BO_ 224 PT_WheelTorques: 8 PT", "BO_ 224 PT_WheelTorques: 8 ESC", "PT_WheelTorques: sender"),
        ("cycle", 'BA_ "GenMsgCycleTime" BO_ 769 20;', 'BA_ "GenMsgCycleTime" BO_ 769 10;',
         "MUE_WheelMuLong: cycle_ms"),
        ("data id", 'BA_ "E2E_DataID" BO_ 192 192;', 'BA_ "E2E_DataID" BO_ 192 193;', "ESC_VehicleDynamics: e2e"),
        ("profile", 'BA_ "E2E_Profile" BO_ 770 "P1_BOTH";', 'BA_ "E2E_Profile" BO_ 770 "P1_ALT";',
         "MUE_WheelMuLat: e2e"),
        ("counter position", "ESC_WheelSpeeds_F_Counter : 8|4@1+", "ESC_WheelSpeeds_F_Counter : 9|4@1+",
         "ESC_WheelSpeeds_F.ESC_WheelSpeeds_F_Counter: start"),
        ("crc name", "SG_ INS_Velocity_CRC :", "SG_ INS_CRC :", "INS_Velocity.INS_Velocity_CRC: missing"),
        ("node", "BU_: ESC SAS PT INS MUE", "BU_: ESC SAS PT MUE", "nodes"),
    ]

    MATRIX_MUTATIONS = [
        ("start in the page", "`SAS_Speed 32|16@1- (0.1,0) deg/s`", "`SAS_Speed 33|16@1- (0.1,0) deg/s`",
         ["SAS_SteeringWheel.SAS_Speed: start"]),
        # ESC_WheelSpeeds_R is "the same layout": changing the front scaling must change the rear one too.
        ("inherited scaling", "`WhlSpd_FR 32|16@1+ (0.01,0) km/h`", "`WhlSpd_FR 32|16@1+ (0.02,0) km/h`",
         ["ESC_WheelSpeeds_F.WhlSpd_FR: factor", "ESC_WheelSpeeds_R.WhlSpd_RR: factor"]),
        ("list sna", "`MUE_MuX_RR 52|12`; SNA 4095", "`MUE_MuX_RR 52|12`; SNA 0",
         ["MUE_WheelMuLong.MUE_MuX_FL: sna", "MUE_WheelMuLat.MUE_MuY_RR: sna"]),
        ("cycle in the table", "| MUE_Diagnostics | 0x310 | 100 ms |", "| MUE_Diagnostics | 0x310 | 50 ms |",
         ["MUE_Diagnostics: cycle_ms"]),
        ("enumeration", "5 snow, 6 ice, 7 SNA", "5 snow, 6 ice, 7 slush, 8 SNA", ["MUE_RoadClass"]),
        ("e2e max delta", "A counter jump of 2..3", "A counter jump of 2..4", ["e2e"]),
    ]

    def test_unmutated_copy_has_no_difference(self):
        self.assertEqual(differences(), [])

    def test_each_dbc_mutation_is_reported(self):
        for label, old, new, expected in self.DBC_MUTATIONS:
            with self.subTest(mutation=label):
                self.assertEqual(DBC_TEXT.count(old), 1, f"mutation anchor not unique: {old!r}")
                diffs = differences(dbc_text=DBC_TEXT.replace(old, new))
                self.assertTrue(any(expected in d for d in diffs), f"{label}: {expected!r} not in {diffs}")

    def test_each_matrix_mutation_is_reported(self):
        for label, old, new, expected in self.MATRIX_MUTATIONS:
            with self.subTest(mutation=label):
                self.assertEqual(MATRIX_TEXT.count(old), 1, f"mutation anchor not unique: {old!r}")
                diffs = differences(matrix_text=MATRIX_TEXT.replace(old, new))
                for item in expected:
                    self.assertTrue(any(item in d for d in diffs), f"{label}: {item!r} not in {diffs}")

    def test_a_misplaced_signal_is_a_layout_problem(self):
        dbc = dbc_reader.parse_dbc(DBC_TEXT.replace(" SG_ MUE_MuUpper : 38|11@1+", " SG_ MUE_MuUpper : 37|11@1+"))
        self.assertIn("MUE_RoadFriction.MUE_MuUpper overlaps MUE_MuLower",
                      contract_compare.layout_problems(dbc.frames["MUE_RoadFriction"]))
        dbc = dbc_reader.parse_dbc(DBC_TEXT.replace(" SG_ VDY_LongAccel : 55|16@0-", " SG_ VDY_LongAccel : 63|16@0-"))
        self.assertTrue(any("outside" in p for p in contract_compare.layout_problems(dbc.frames["ESC_VehicleDynamics"])))


if __name__ == "__main__":
    unittest.main()
