"""The Python reader against a record written by a real shock run.

GRAINDEM_SHOCK_DIR names a shock run's output folder (sensors.gdsn beside
the arrivals.csv the C++ analysis wrote from the same record)."""
import csv
import os
import shutil
import tempfile
import unittest

import numpy as np

from graindem import RecordError, read_record
from _support import env_dir


class SensorRecordTest(unittest.TestCase):
    def setUp(self):
        self.dir = env_dir("GRAINDEM_SHOCK_DIR")
        self.path = os.path.join(self.dir, "sensors.gdsn")

    def test_matches_the_analysis_of_the_same_record(self):
        r = read_record(self.path, verify=True)
        self.assertEqual(r.quantities[:3], ["count", "force", "force_y"])
        self.assertGreater(len(r.times), 2)
        self.assertTrue(np.all(np.diff(r.times) > 0))
        count = r.grid("count_in")[0]
        overlap = r.grid("overlap_pp_in")[0]
        with open(os.path.join(self.dir, "arrivals.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), r.ny * r.nz)
        for n, row in enumerate(rows):
            k, j = divmod(n, r.ny)
            self.assertAlmostEqual(float(row["y_m"]), r.y_center[j], places=6)
            self.assertAlmostEqual(float(row["z_m"]), r.z_center[k], places=6)
            self.assertEqual(float(row["count0"]), float(count[k, j]))
            self.assertAlmostEqual(float(row["delta0_m"]), float(overlap[k, j]), delta=1e-5 * abs(float(overlap[k, j])))
        self.assertEqual(r.heights.shape, (len(r.times), len(r.column_center)))
        # version 4: the same tracked particles under the authors' cut, within a grain of graindem's
        self.assertEqual(r.tracked_authors.shape, r.tracked.shape)
        self.assertLess(float(np.nanmax(np.abs(r.tracked_authors - r.tracked))), 2.5e-3)
        self.assertIn("speed", r.meta)

    def test_a_corrupted_byte_is_refused_with_verification(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.gdsn")
            shutil.copy(self.path, bad)
            size = os.path.getsize(bad)
            with open(bad, "r+b") as f:
                f.seek(size - 20)
                b = f.read(1)
                f.seek(size - 20)
                f.write(bytes([b[0] ^ 0xFF]))
            with self.assertRaisesRegex(RecordError, "checksum mismatch"):
                read_record(bad, verify=True)

    def test_a_truncated_tail_is_refused_or_dropped(self):
        whole = read_record(self.path)
        with tempfile.TemporaryDirectory() as tmp:
            cut = os.path.join(tmp, "cut.gdsn")
            with open(self.path, "rb") as f, open(cut, "wb") as g:
                data = f.read()
                g.write(data[: len(data) - 30])
            with self.assertRaisesRegex(RecordError, "truncated"):
                read_record(cut)
            kept = read_record(cut, keep_complete=True)
            self.assertEqual(len(kept.times), len(whole.times) - 1)
            np.testing.assert_array_equal(kept.grid("force")[-1], whole.grid("force")[-2])

    def test_not_a_record(self):
        with tempfile.TemporaryDirectory() as tmp:
            other = os.path.join(tmp, "other.gdsn")
            with open(other, "wb") as f:
                f.write(b"GDCHECKP" + bytes(40))
            with self.assertRaisesRegex(RecordError, "not a graindem sensor record"):
                read_record(other)



class Hdf5Test(unittest.TestCase):
    def test_export_round_trip(self):
        try:
            import h5py
        except ImportError:
            raise unittest.SkipTest("h5py is not installed (Debian: python3-h5py)")
        from graindem.sensor_record import to_hdf5

        path = os.path.join(env_dir("GRAINDEM_SHOCK_DIR"), "sensors.gdsn")
        r = read_record(path)
        with tempfile.TemporaryDirectory() as tmp:
            out = to_hdf5(r, os.path.join(tmp, "sensors.h5"))
            with h5py.File(out, "r") as h:
                np.testing.assert_array_equal(h["time"][:], r.times)
                np.testing.assert_array_equal(h["grid/force_in"][:], r.grid("force_in"))
                self.assertEqual(h["grid/force"].attrs["unit"], "N")
                self.assertEqual(h.attrs["meta.speed"], r.meta["speed"])
                np.testing.assert_array_equal(h["columns/height"][:], r.heights)
                if len(r.tracer_ids):
                    self.assertEqual(h["tracers/position"].shape, (len(r.times), len(r.tracer_ids), 3))


if __name__ == "__main__":
    unittest.main()
