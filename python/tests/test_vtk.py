"""The ParaView files of a real shock run (`shock --dump-at 0,0.002,0.004
--vtk`, the test suite's smoke run): the series lists every frame, the walls
and the moving source sheet; each frame holds the dump's particles, to the
bit."""
import os
import unittest

import numpy as np

from graindem.dump import read_dump
from graindem.vtk import VtkError, read_pvd, read_vtp

from _support import env_dir


class ParaViewFilesTest(unittest.TestCase):
    def setUp(self):
        self.dir = env_dir("GRAINDEM_SHOCK_DIR")
        self.series = read_pvd(os.path.join(self.dir, "frames.pvd"))

    def test_the_series(self):
        parts = {}
        for time, part, path in self.series:
            self.assertTrue(os.path.exists(path), path)
            parts.setdefault(part, []).append(time)
        # (the times are the run's own, t - t0 in steps of dt)
        np.testing.assert_allclose(parts[0], [0.0, 0.002, 0.004], rtol=0, atol=1e-12)  # the particles at each dump
        # the walls, one file listed at every frame's time (ParaView shows a
        # time's entries only: listed once, they would vanish after t = 0)
        np.testing.assert_allclose(parts[1], parts[0], rtol=0, atol=0)
        np.testing.assert_allclose(parts[2], [0.002, 0.004], rtol=0, atol=1e-12)  # the source after it started

    def test_a_frame_is_its_dump(self):
        frame = read_vtp(os.path.join(self.dir, "dump_0.002000.vtp"))
        dump = list(read_dump(os.path.join(self.dir, "dump_0.002000.dump")))[-1]
        self.assertAlmostEqual(frame.time, 0.002, places=12)
        self.assertEqual(frame.points, len(dump))
        self.assertEqual(frame.verts, len(dump))
        order = np.argsort(frame["id"])
        by_id = np.argsort(dump["id"])
        np.testing.assert_array_equal(frame["id"][order], dump["id"][by_id])
        # the dump prints 17 significant digits, the frame holds the doubles
        for k, axis in enumerate("xyz"):
            np.testing.assert_array_equal(frame["Points"][order, k], dump[axis][by_id])
        np.testing.assert_array_equal(frame["velocity"][order, 1], dump["vy"][by_id])
        self.assertIn("f_mag", frame)

    def test_walls_and_source(self):
        walls = read_vtp(os.path.join(self.dir, "walls.vtp"))
        self.assertEqual(walls.polys, 3)
        np.testing.assert_array_equal(walls["wall"], [0, 1, 1])
        # the floor at z = 0, the end walls at y = 0 and y = L
        corners = walls["Points"]
        np.testing.assert_array_equal(corners[:4, 2], 0)
        self.assertEqual(corners[4:8, 1].max(), 0)
        self.assertGreater(corners[8:12, 1].min(), 0)
        early = read_vtp(os.path.join(self.dir, "source_0.002000.vtp"))
        late = read_vtp(os.path.join(self.dir, "source_0.004000.vtp"))
        self.assertEqual(early.polys, 1)
        # the P piston's sheet, given v_p = 1 m/s along +y, has moved on into the bed
        self.assertGreater(late["Points"][0, 1], early["Points"][0, 1])
        self.assertLess(late["Points"][0, 1] - early["Points"][0, 1], 0.0021)

    def test_not_a_vtp(self):
        with self.assertRaises(VtkError):
            read_vtp(os.path.join(self.dir, "frames.pvd"))


if __name__ == "__main__":
    unittest.main()
