"""The dump reader on LIGGGHTS 3.8.0's own dumps (tests/liggghts/reference),
the same gzip-compressed, and the headers LAMMPS writes with dump_modify
units/time."""
import gzip
import os
import shutil
import tempfile
import unittest

import numpy as np

from graindem.dump import DumpError, last_frame, read_dump

REFERENCE = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "liggghts", "reference")


class DumpTest(unittest.TestCase):
    def setUp(self):
        self.path = os.path.join(REFERENCE, "packing.dump")
        with open(self.path) as f:
            self.text = f.read()

    def test_every_frame_of_a_liggghts_dump(self):
        frames = list(read_dump(self.path))
        self.assertEqual(len(frames), self.text.count("ITEM: TIMESTEP"))
        f = frames[0]
        self.assertEqual(f.timestep, 0)
        self.assertEqual(len(f), 300)
        self.assertEqual(f.boundary, ["pp", "pp", "ff"])
        np.testing.assert_array_equal(f.box, [[0, 0.015], [0, 0.015], [0, 0.06]])
        self.assertEqual(f.columns[:5], ["id", "type", "radius", "mass", "x"])
        # the first atom line, to the last digit LIGGGHTS printed
        self.assertEqual(f["x"][0], 0.0042559982114902424)
        self.assertEqual(f["omegaz"][2], 3.3156059523919907)
        self.assertEqual(list(f.ids()[:3]), [1, 2, 3])
        self.assertIsNone(f.time)
        with self.assertRaisesRegex(KeyError, "no column 'tqx'"):
            f["tqx"]

    def test_gzip_and_the_last_frame(self):
        frames = list(read_dump(self.path))
        with tempfile.TemporaryDirectory() as tmp:
            gz = os.path.join(tmp, "packing.dump.gz")
            with open(self.path, "rb") as src, gzip.open(gz, "wb") as dst:
                shutil.copyfileobj(src, dst)
            zipped = list(read_dump(gz))
            self.assertEqual(len(zipped), len(frames))
            np.testing.assert_array_equal(zipped[-1].data, frames[-1].data)
            last = last_frame(gz)
            self.assertEqual(last.timestep, frames[-1].timestep)
            np.testing.assert_array_equal(last.data, frames[-1].data)

    def test_units_and_time_headers(self):
        # as LAMMPS writes them with `dump_modify ... units yes time yes`
        head = "ITEM: UNITS\nsi\nITEM: TIME\n0.0125\n"
        with tempfile.TemporaryDirectory() as tmp:
            p = os.path.join(tmp, "timed.dump")
            with open(p, "w") as f:
                f.write(head + self.text.split("ITEM: TIMESTEP", 2)[1].join(["ITEM: TIMESTEP", ""]))
            (frame,) = list(read_dump(p))
            self.assertEqual(frame.units, "si")
            self.assertEqual(frame.time, 0.0125)
            self.assertEqual(frame.timestep, 0)

    def test_refusals(self):
        with tempfile.TemporaryDirectory() as tmp:
            tri = os.path.join(tmp, "tri.dump")
            with open(tri, "w") as f:
                f.write("ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
                        "0 1 0\n0 1 0\n0 1 0\nITEM: ATOMS id x y z\n1 0.5 0.5 0.5\n")
            with self.assertRaisesRegex(DumpError, "triclinic"):
                list(read_dump(tri))
            short = os.path.join(tmp, "short.dump")
            with open(short, "w") as f:
                f.write(self.text[: self.text.index("ITEM: ATOMS") + 400])
            with self.assertRaises(DumpError):
                list(read_dump(short))
            with self.assertRaisesRegex(DumpError, "no dump matches"):
                list(read_dump(os.path.join(tmp, "none*.dump")))


if __name__ == "__main__":
    unittest.main()
