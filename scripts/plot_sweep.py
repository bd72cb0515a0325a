#!/usr/bin/python3
"""Draws a gymrpc-sweep directory's heatmaps to PNGs.

    /usr/bin/python3 scripts/plot_sweep.py DIR [--dpi 100]

gymrpc-sweep runs it at the end of a sweep; run it alone to draw again. It
reads DIR/combinations.csv (one row per combination: a column per swept
hyperparameter, in the grid's order, then finished, failed, eval_max_return,
eval_mean_return and, with a baseline, eval_max_return_ratio and
eval_mean_return_ratio) and DIR/baseline.csv when there is one.

For each pair of swept hyperparameters (y, x), y the one given first, it
writes DIR/heatmap_<y>_by_<x>.png: heatmaps of the maximum and of the mean
evaluation return (each over a run's final evaluation episodes, averaged over
the combination's finished seeds), and with a baseline the same divided by
the baseline's maximum and mean. A third swept hyperparameter gives one panel
per value of it (a row per figure, a column per value); further ones are
averaged over. A single swept hyperparameter gives DIR/heatmap_<y>.png, one
column. Cells are annotated with their values; a combination without a
finished run is grey. Beside each PNG, DIR/heatmap_*.csv holds the numbers of
its cells: statistic (max, mean, max_ratio, mean_ratio), panel ("name=value"
of the third hyperparameter, or empty), y, x (the values; x empty with a
single hyperparameter) and value (empty for a cell without a figure).

Uses Debian's python3-matplotlib (installed by scripts/setup), hence
/usr/bin/python3.
"""

import argparse
import csv
import itertools
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # Files only: no display needed.
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)

def read_rows(path):
    """The header and the rows (as dicts) of a CSV file."""
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames or [], list(reader)


def number(text):
    """A figure of combinations.csv, or None for an empty field."""
    return float(text) if text not in ("", None) else None


def label(value):
    """A hyperparameter value for an axis: numbers to 3 significant digits."""
    try:
        return f"{float(value):.3g}"
    except ValueError:
        return value


def statistics(baseline):
    """(name in the CSVs, column of combinations.csv, title) of each figure."""
    stats = [("max", "eval_max_return", "max return"),
             ("mean", "eval_mean_return", "mean return")]
    if baseline:
        name = baseline["baseline"]
        stats += [
            ("max_ratio", "eval_max_return_ratio",
             f"max / {name}'s max ({float(baseline['eval_max_return']):.4g})"),
            ("mean_ratio", "eval_mean_return_ratio",
             f"mean / {name}'s mean "
             f"({float(baseline['eval_mean_return']):.4g})")]
    return stats


def cell_values(rows, column, y, x, panel, y_values, x_values, panel_value):
    """The grid of one panel: rows of y, columns of x, each the mean of the
    combinations' figures there (one combination, unless further swept
    hyperparameters are averaged over), or None."""
    sums = {}
    for row in rows:
        if panel and row[panel] != panel_value:
            continue
        value = number(row[column])
        if value is None:
            continue
        key = (row[y], row[x] if x else "")
        total, count = sums.get(key, (0.0, 0))
        sums[key] = (total + value, count + 1)
    return [[(sums[(yv, xv)][0] / sums[(yv, xv)][1]) if (yv, xv) in sums
             else None for xv in x_values] for yv in y_values]


def draw(out_png, out_csv, rows, y, x, panel, values_of, stats, dpi):
    """One heatmap figure and its numbers."""
    y_values = values_of[y]
    x_values = values_of[x] if x else [""]
    panel_values = values_of[panel] if panel else [None]
    if panel:
        n_rows, n_cols = len(stats), len(panel_values)
        places = [(s, p) for s in range(len(stats))
                  for p in range(len(panel_values))]
    else:
        # Fig. 16's layout in *Reinforcement Learning for Control of Mechatronic
        # Systems*, section 3.1.3: max and mean side by side, ratios below.
        n_rows, n_cols = math.ceil(len(stats) / 2), 2
        places = [(s, 0) for s in range(len(stats))]
    cell = 0.75
    width = max(3.6, cell * len(x_values) + 2.0)
    height = max(2.8, cell * len(y_values) + 1.5)
    figure, axes_grid = plt.subplots(n_rows, n_cols,
                                     figsize=(width * n_cols, height * n_rows),
                                     squeeze=False)
    numbers = []
    for index, (s, p) in enumerate(places):
        name, column, title = stats[s]
        grids = [cell_values(rows, column, y, x, panel, y_values, x_values, pv)
                 for pv in panel_values]
        finite = [v for g in grids for line in g for v in line
                  if v is not None]
        low, high = (min(finite), max(finite)) if finite else (0.0, 1.0)
        if low == high:
            low, high = low - 0.5, high + 0.5
        grid = grids[p]
        axes = (axes_grid[s][p] if panel
                else axes_grid[index // 2][index % 2])
        masked = [[math.nan if v is None else v for v in line]
                  for line in grid]
        cmap = plt.get_cmap("viridis").copy()
        cmap.set_bad("lightgrey")
        image = axes.imshow(masked, origin="lower", cmap=cmap, vmin=low,
                            vmax=high, aspect="auto")
        middle = (low + high) / 2
        for i, line in enumerate(grid):
            for j, value in enumerate(line):
                if value is None:
                    text = "–"
                elif name.endswith("ratio"):
                    text = f"{value:.2f}"
                else:
                    text = f"{value:.4g}"
                axes.text(j, i, text, ha="center", va="center", fontsize=8,
                          color="black" if value is None or value > middle
                          else "white")
                numbers.append([name, f"{panel}={panel_values[p]}"
                                if panel else "", y_values[i], x_values[j],
                                "" if value is None else repr(value)])
        axes.set_xticks(range(len(x_values)))
        axes.set_xticklabels([label(v) for v in x_values] if x else [""])
        axes.set_yticks(range(len(y_values)))
        axes.set_yticklabels([label(v) for v in y_values])
        axes.set_xlabel(x or "")
        axes.set_ylabel(y)
        axes.set_title(title + (f"\n{panel}={label(panel_values[p])}"
                                if panel else ""), fontsize=10)
        figure.colorbar(image, ax=axes, shrink=0.8)
    for s in range(n_rows):  # An odd number of figures leaves a panel empty.
        for p in range(n_cols):
            if not axes_grid[s][p].has_data():
                axes_grid[s][p].axis("off")
    figure.tight_layout()
    figure.savefig(out_png, dpi=dpi)
    plt.close(figure)
    with out_csv.open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(["statistic", "panel", "y", "x", "value"])
        writer.writerows(numbers)
    print(f"wrote {out_png}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep_dir", type=pathlib.Path)
    parser.add_argument("--dpi", type=int, default=100)
    args = parser.parse_args()
    combinations = args.sweep_dir / "combinations.csv"
    if not combinations.exists():
        sys.exit(f"{combinations} does not exist: is {args.sweep_dir} the "
                 "--out of a gymrpc-sweep that finished?")
    header, rows = read_rows(combinations)
    swept = header[:header.index("finished")]
    if not swept:
        sys.exit(f"{combinations} sweeps no hyperparameter: nothing to draw")
    values_of = {name: list(dict.fromkeys(row[name] for row in rows))
                 for name in swept}
    baseline_file = args.sweep_dir / "baseline.csv"
    baseline = (read_rows(baseline_file)[1][0] if baseline_file.exists()
                and "eval_max_return_ratio" in header else None)
    stats = statistics(baseline)
    pairs = list(itertools.combinations(swept, 2)) or [(swept[0], None)]
    for y, x in pairs:
        others = [name for name in swept if name not in (y, x)]
        panel = others[0] if others else None
        stem = f"heatmap_{y}_by_{x}" if x else f"heatmap_{y}"
        draw(args.sweep_dir / f"{stem}.png", args.sweep_dir / f"{stem}.csv",
             rows, y, x, panel, values_of, stats, args.dpi)


if __name__ == "__main__":
    main()
