#!/usr/bin/env python3
"""scripts/plot_learning_curve.py draws a run's CSV logs to a PNG.

Run by CTest with Debian's interpreter (python3-matplotlib), on logs written
here in gymrpc-train's format.
"""

import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = (pathlib.Path(__file__).resolve().parents[2] / "scripts" /
          "plot_learning_curve.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class PlotLearningCurveTest(unittest.TestCase):

    def plot(self, run_dir, *flags):
        return subprocess.run([sys.executable, str(SCRIPT), str(run_dir)] +
                              list(flags), capture_output=True, text=True,
                              timeout=120, check=False)

    def test_draws_episodes_evaluations_and_a_baseline(self):
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            (run / "episodes.csv").write_text(
                "episode,total_steps,length,return,terminated,wall_seconds\n" +
                "".join(f"{k},{10 * k},10,{k % 7},1,0.1\n"
                        for k in range(1, 51)))
            (run / "eval.csv").write_text(
                "total_steps,episode,mean_return,std_return,mean_length,best\n"
                "250,25,3,1,10,1\n500,50,5,1,10,1\n")
            out = run / "curve.png"
            result = self.plot(run, "--out", str(out), "--window", "10",
                               "--baseline", "4", "--baseline_label", "PID",
                               "--ylim", "-1", "8")
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertIn(f"wrote {out}", result.stdout)
            self.assertEqual(out.read_bytes()[:8], PNG_SIGNATURE)

    def test_a_run_without_episodes_is_an_error(self):
        with tempfile.TemporaryDirectory() as run:
            result = self.plot(run)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("no episodes to plot", result.stderr)


if __name__ == "__main__":
    unittest.main()
