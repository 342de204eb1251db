"""Tables and figures from the outputs of real runs (the smoke shock and
sweep of the test suite) and the paper's tables."""
import os
import tempfile
import unittest

import numpy as np

from graindem.figures import shock_figure, sweep_figure
from graindem.tables import read_table
from _support import env_dir

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
PAPER = os.path.join(ROOT, "data", "paper", "wave_sweep.csv")


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 20000


class TablesTest(unittest.TestCase):
    def test_the_papers_sweep(self):
        t = read_table(PAPER)
        self.assertEqual(t.names[:4], ["bed", "n", "cw_mean", "cw_sigma"])
        loose = [r for r in t.rows() if r["bed"] == "L" and r["n"] == 1]
        self.assertEqual(len(loose), 1)
        self.assertEqual(loose[0]["cp_mean"], 8.31)

    def test_a_shock_runs_tables(self):
        d = env_dir("GRAINDEM_SHOCK_DIR")
        s = read_table(os.path.join(d, "summary.csv"))
        self.assertEqual(len(s), 1)
        self.assertEqual(s["wave"][0], "P")
        self.assertEqual(s["v_p_m_s"][0], 1.0)
        depth = read_table(os.path.join(d, "depth.csv"))
        self.assertTrue(np.all(np.diff(depth["depth_m"]) < 0))

    def test_a_ragged_table_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            p = os.path.join(tmp, "bad.csv")
            with open(p, "w") as f:
                f.write("a,b\n1,2\n3\n")
            with self.assertRaisesRegex(ValueError, "row 2 has 1 values"):
                read_table(p)


class FiguresTest(unittest.TestCase):
    def test_the_shock_figure(self):
        d = env_dir("GRAINDEM_SHOCK_DIR")
        with tempfile.TemporaryDirectory() as tmp:
            out = shock_figure(d, os.path.join(tmp, "shock.png"))
            self.assertTrue(is_png(out))

    def test_the_sweep_figure_beside_the_paper(self):
        d = env_dir("GRAINDEM_SWEEP_DIR")
        with tempfile.TemporaryDirectory() as tmp:
            out = sweep_figure(d, os.path.join(tmp, "sweep.png"), paper=PAPER, bed="L")
            self.assertTrue(is_png(out))


if __name__ == "__main__":
    unittest.main()
