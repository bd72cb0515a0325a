#!/usr/bin/env python3
"""scripts/plot_sweep.py draws a sweep directory's heatmaps to PNGs.

Run by CTest with Debian's interpreter (python3-matplotlib), on
combinations.csv files written here in gymrpc-sweep's format: three swept
hyperparameters (a panel per value of the third), four (the fourth averaged
over), a baseline's ratios, and a combination without a finished run.
(tests/integration/sweep_test.cc runs it through gymrpc-sweep on one and two.)
"""

import csv
import itertools
import pathlib
import struct
import subprocess
import sys
import tempfile
import unittest

SCRIPT = (pathlib.Path(__file__).resolve().parents[2] / "scripts" /
          "plot_sweep.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HEADER = ["finished", "failed", "eval_max_return", "eval_mean_return",
          "eval_max_return_ratio", "eval_mean_return_ratio"]


def write_sweep(directory, axes, missing=()):
    """combinations.csv over `axes` (name -> values), combination i with max
    i + 1 and mean i (none for the indices in `missing`), and a baseline with
    max 20 and mean 10. Returns the combinations as dicts."""
    combinations = []
    with (directory / "combinations.csv").open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(list(axes) + HEADER)
        for i, values in enumerate(itertools.product(*axes.values())):
            row = dict(zip(axes, values))
            if i in missing:
                figures = [0, 1, "", "", "", ""]
            else:
                figures = [1, 0, i + 1, i, (i + 1) / 20, i / 10]
            row.update(zip(HEADER, figures))
            writer.writerow(list(values) + figures)
            combinations.append(row)
    (directory / "baseline.csv").write_text(
        "baseline,episodes,eval_mean_return,eval_max_return,eval_min_return,"
        "eval_std_return\npid,10,10,20,0,1\n")
    return combinations


def cells(path):
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


class PlotSweepTest(unittest.TestCase):

    def plot(self, directory):
        return subprocess.run([sys.executable, str(SCRIPT), str(directory)],
                              capture_output=True, text=True, timeout=120,
                              check=False)

    def assert_png(self, path):
        header = path.read_bytes()[:24]
        self.assertEqual(header[:8], PNG_SIGNATURE, path)
        width, height = struct.unpack(">II", header[16:24])
        self.assertGreater(width, 300, path)
        self.assertGreater(height, 300, path)

    def test_three_hyperparameters_give_a_panel_per_value_of_the_third(self):
        with tempfile.TemporaryDirectory() as directory:
            directory = pathlib.Path(directory)
            axes = {"a": ["1", "2"], "b": ["x", "y"],
                    "c": ["0.1", "0.2", "0.3"]}
            combinations = write_sweep(directory, axes, missing={3})
            result = self.plot(directory)
            self.assertEqual(result.returncode, 0, result.stderr)
            for stem in ("heatmap_a_by_b", "heatmap_a_by_c", "heatmap_b_by_c"):
                self.assertIn(f"wrote {directory / stem}.png", result.stdout)
                self.assert_png(directory / f"{stem}.png")
                # Each combination once per figure: 4 figures x 12 cells.
                self.assertEqual(len(cells(directory / f"{stem}.csv")), 48)
            by_cell = {(c["statistic"], c["panel"], c["y"], c["x"]): c["value"]
                       for c in cells(directory / "heatmap_a_by_b.csv")}
            for row in combinations:
                key = ("mean", f"c={row['c']}", row["a"], row["b"])
                if row["eval_mean_return"] == "":
                    self.assertEqual(by_cell[key], "")
                else:
                    self.assertAlmostEqual(float(by_cell[key]),
                                           row["eval_mean_return"])
                ratio = by_cell[("max_ratio",) + key[1:]]
                if ratio:
                    self.assertAlmostEqual(float(ratio),
                                           row["eval_max_return"] / 20)

    def test_hyperparameters_beyond_three_are_averaged_over(self):
        with tempfile.TemporaryDirectory() as directory:
            directory = pathlib.Path(directory)
            axes = {"a": ["1", "2"], "b": ["x", "y"], "c": ["p", "q"],
                    "d": ["u", "v"]}
            combinations = write_sweep(directory, axes)
            result = self.plot(directory)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertEqual(len(list(directory.glob("heatmap_*.png"))), 6)
            by_cell = {(c["statistic"], c["panel"], c["y"], c["x"]): c["value"]
                       for c in cells(directory / "heatmap_a_by_b.csv")}
            self.assertEqual(len(by_cell), 4 * 2 * 2 * 2)
            for row in combinations:
                same = [r["eval_mean_return"] for r in combinations
                        if (r["a"], r["b"], r["c"]) ==
                        (row["a"], row["b"], row["c"])]
                self.assertAlmostEqual(
                    float(by_cell[("mean", f"c={row['c']}", row["a"],
                                   row["b"])]), sum(same) / len(same))

    def test_a_directory_without_combinations_is_an_error(self):
        with tempfile.TemporaryDirectory() as directory:
            result = self.plot(directory)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("combinations.csv does not exist", result.stderr)


if __name__ == "__main__":
    unittest.main()
