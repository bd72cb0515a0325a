#!/usr/bin/env python3
"""scripts/plot_episode.py draws gymrpc-episode's traces and prints their figures.

Run by CTest with Debian's interpreter (python3-matplotlib), on traces written here in
gymrpc-episode's format (rl/train/episode_trace.h).
"""

import pathlib
import subprocess
import sys
import tempfile
import unittest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "plot_episode.py"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def elevator_trace(path, offset):
    """Three steps of an elevator whose car is `offset` m below the setpoint."""
    header = ("step,time,reward,return,terminated,truncated," +
              ",".join(f"observation_{i}" for i in range(8)) +
              ",action_0,info_pid_torque,info_time,info_torque\n")
    rows = ["0,0,0,0,0,0,0,0,0,0,-50,50,20,0,,0,0,0\n"]
    total = 0.0
    for k, acceleration in enumerate([0.5, -1.5, 0.2], start=1):
        reward = -10 * offset
        total += reward
        rows.append(f"{k},{k / 10},{reward},{total},0,0,{k},{k - offset},0.1,{acceleration},"
                    f"-50,50,20,{k + 1},5,3,{k / 10},5\n")
    path.write_text(header + "".join(rows))


class PlotEpisodeTest(unittest.TestCase):

    def plot(self, *arguments):
        return subprocess.run([sys.executable, str(SCRIPT)] + [str(a) for a in arguments],
                              capture_output=True, text=True, timeout=120, check=False)

    def test_elevator_traces_side_by_side_with_their_figures(self):
        with tempfile.TemporaryDirectory() as scratch:
            scratch = pathlib.Path(scratch)
            elevator_trace(scratch / "pid.csv", 0.01)
            elevator_trace(scratch / "dqn.csv", 0.04)
            out = scratch / "figures" / "episodes.png"
            result = self.plot(scratch / "pid.csv", scratch / "dqn.csv", "--labels",
                               "PID alone,DQN alone", "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertEqual(out.read_bytes()[:8], PNG_SIGNATURE)
            lines = result.stdout.splitlines()
            # Mean |position - setpoint| over the steps, the largest |acceleration|.
            self.assertIn("PID alone: mean_error_m=0.01 peak_acceleration=1.5 return=-0.3",
                          lines[0])
            self.assertIn("DQN alone: mean_error_m=0.04 peak_acceleration=1.5 return=-1.2",
                          lines[1])

    def test_labels_must_match_and_traces_must_be_of_one_environment(self):
        with tempfile.TemporaryDirectory() as scratch:
            scratch = pathlib.Path(scratch)
            elevator_trace(scratch / "a.csv", 0.01)
            result = self.plot(scratch / "a.csv", "--labels", "one,two", "--out",
                               scratch / "x.png")
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("2 labels for 1 traces", result.stderr)
            (scratch / "b.csv").write_text(
                "step,time,reward,return,terminated,truncated,observation_0,action_0\n"
                "0,0,0,0,0,0,1,\n1,1,1,1,0,0,2,0\n")
            result = self.plot(scratch / "a.csv", scratch / "b.csv", "--out", scratch / "x.png")
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("traces of different environments", result.stderr)


if __name__ == "__main__":
    unittest.main()
