#!/usr/bin/python3
"""Draws a gymrpc-train run's learning curve to a PNG.

Reads DIR/episodes.csv (one row per training episode) and, when present,
DIR/eval.csv (the periodic greedy evaluations), and plots the episode returns,
their moving average and the evaluations against the environment steps:

    /usr/bin/python3 scripts/plot_learning_curve.py runs/taxi \
        [--out runs/taxi/learning_curve.png] [--window 100] [--title TEXT]
        [--baseline RETURN --baseline_label "PID alone"] [--ylim LOW HIGH]

Uses Debian's python3-matplotlib (installed by scripts/setup), hence
/usr/bin/python3.
"""

import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # Files only: no display needed.
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)


def read_rows(path):
    """Returns the rows of a CSV file as dicts, or [] when it does not exist."""
    if not path.exists():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def moving_average(values, window):
    """The mean of the last `window` values at each position."""
    averages, total = [], 0.0
    for i, value in enumerate(values):
        total += value
        if i >= window:
            total -= values[i - window]
        averages.append(total / min(i + 1, window))
    return averages


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--window", type=int, default=100)
    parser.add_argument("--title", default=None)
    parser.add_argument("--baseline", type=float, default=None,
                        help="a reference return drawn as a horizontal line")
    parser.add_argument("--baseline_label", default="baseline")
    parser.add_argument("--ylim", type=float, nargs=2, default=None,
                        help="the return axis' range (early episodes can dwarf the rest)")
    args = parser.parse_args()

    episodes = read_rows(args.run_dir / "episodes.csv")
    if not episodes:
        sys.exit(f"{args.run_dir / 'episodes.csv'}: no episodes to plot")
    steps = [int(row["total_steps"]) for row in episodes]
    returns = [float(row["return"]) for row in episodes]
    evaluations = read_rows(args.run_dir / "eval.csv")

    figure, axes = plt.subplots(figsize=(8, 4.5), dpi=100)
    axes.plot(steps, returns, color="0.75", linewidth=0.6,
              label="training episode return")
    axes.plot(steps, moving_average(returns, args.window), color="tab:blue",
              label=f"mean of the last {args.window}")
    if evaluations:
        axes.plot([int(row["total_steps"]) for row in evaluations],
                  [float(row["mean_return"]) for row in evaluations],
                  "o-", color="tab:orange", markersize=3,
                  label="greedy evaluation (mean)")
    if args.baseline is not None:
        axes.axhline(args.baseline, color="tab:green", linestyle="--",
                     label=args.baseline_label)
    if args.ylim:
        axes.set_ylim(*args.ylim)
    axes.set_xlabel("environment steps")
    axes.set_ylabel("return")
    axes.set_title(args.title or args.run_dir.name)
    axes.grid(alpha=0.3)
    axes.legend(loc="lower right")
    figure.tight_layout()
    out = args.out or args.run_dir / "learning_curve.png"
    figure.savefig(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
