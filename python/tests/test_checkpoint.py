"""The checkpoint reader on a bed prepared by the test suite's smoke run,
against the LAMMPS dump prepare wrote of the same bed."""
import os
import tempfile
import unittest

import numpy as np

from graindem.checkpoint import CheckpointError, read_checkpoint
from graindem.dump import last_frame
from _support import env_dir


class CheckpointTest(unittest.TestCase):
    def setUp(self):
        self.dir = env_dir("GRAINDEM_PREPARE_DIR")
        self.path = os.path.join(self.dir, "bed.gdck")

    def test_the_bed_equals_its_dump(self):
        ck = read_checkpoint(self.path)
        dump = last_frame(os.path.join(self.dir, "bed.dump"))
        self.assertEqual(len(ck), len(dump))
        a, b = np.argsort(ck.particles["id"]), np.argsort(dump.ids())
        np.testing.assert_array_equal(ck.particles["id"][a], dump.ids()[b])
        for name in ("x", "y", "z", "radius", "mass", "vx"):
            np.testing.assert_array_equal(ck.particles[name][a], dump[name][b])
        self.assertGreater(ck.dt, 0)
        self.assertIn("made_by", ck.meta)
        self.assertIn("world.density", ck.meta)
        self.assertEqual(len(ck.materials["types"]), 1)
        self.assertTrue(0 <= ck.materials["interactions"][0][0]["restitution"] <= 1)
        # the law's coefficients, derived from that table as LIGGGHTS mixes it
        t = ck.materials["types"][0]
        y_eff = 1.0 / ((1.0 - t["poisson_ratio"] ** 2) / t["youngs_modulus"] * 2)
        self.assertEqual(list(ck.coefficients)[0], "hertz.youngs_effective")
        self.assertAlmostEqual(ck.coefficients["hertz.youngs_effective"][0, 0] / y_eff, 1.0, places=14)
        self.assertEqual(ck.coefficients["tangential_history.friction"][0, 0],
                         ck.materials["interactions"][0][0]["friction"])

    def test_a_file_from_before_the_coefficients(self):
        old = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "before_coefficients.gdck")
        ck = read_checkpoint(old)
        self.assertIsNone(ck.coefficients)
        self.assertEqual(len(ck), 4)

    def test_a_corrupted_byte_is_refused(self):
        with open(self.path, "rb") as f:
            data = bytearray(f.read())
        data[len(data) // 2] ^= 0x01
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.gdck")
            with open(bad, "wb") as f:
                f.write(data)
            with self.assertRaisesRegex(CheckpointError, "checksum mismatch"):
                read_checkpoint(bad)
            with open(bad, "wb") as f:
                f.write(bytes(data[:-10]))
            with self.assertRaisesRegex(CheckpointError, "announces"):
                read_checkpoint(bad)
            with open(bad, "wb") as f:
                f.write(b"GDSENSOR" + bytes(64))
            with self.assertRaisesRegex(CheckpointError, "not a graindem checkpoint"):
                read_checkpoint(bad)


if __name__ == "__main__":
    unittest.main()
