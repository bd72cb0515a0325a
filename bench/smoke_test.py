#!/usr/bin/python3
"""Smoke test of a figure bench (ctest bench.*_smoke): runs it with the arguments given, and
checks that it exits 0 and prints at least one figure, each a valid JSON object with every key
of bench/figure.h's schema and sane values, and every figure named with --expect. Asserts
nothing about time or memory. With --comparisons, the lines are training_speed_bench's
comparisons instead, and with --measured each must have its anchor measured (a ratio).

    smoke_test.py [--comparisons [--measured]] [--expect=NAME ...] build/bench/wire_latency_bench
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402  (after the path)


def check(figure):
    """None, or what is wrong with the figure's values."""
    for side in ("", "baseline_"):
        p50, p99 = figure[f"{side}p50"], figure[f"{side}p99"]
        if figure["single_value"]:
            # One measurement a side; a memory difference may be 0, the baseline may not.
            if p50 != p99 or (side and p50 <= 0):
                return f"expected {side}p50 == {side}p99{' > 0' if side else ''}"
        elif figure["higher_is_better"]:
            # A rate's slow tail is its low end.
            if not 0 < p99 <= p50:
                return f"expected 0 < {side}p99 <= {side}p50"
        elif not 0 < p50 <= p99:
            return f"expected 0 < {side}p50 <= {side}p99"
    if figure["samples"] <= 0:
        return "no samples"
    # A note says what a figure without a target is for (bench/figure.h).
    note = figure.get("target_note")
    if note is not None and (not isinstance(note, str) or not note
                             or figure.get("target_ratio_p50") is not None):
        return "target_note must be null, or a non-empty string on a figure without a target"
    return None


def check_comparison(comparison):
    """None, or what is wrong with a comparison's values."""
    for key in ("runs", "training_seconds_p50", "wall_seconds_p50", "steps_p50",
                "steps_per_second_p50", "target_ratio"):
        if comparison[key] <= 0:
            return f"expected {key} > 0"
    if not comparison["training_seconds_p50"] <= comparison["training_seconds_max"]:
        return "expected training_seconds_p50 <= training_seconds_max"
    if not 0 <= comparison["reached"] <= comparison["runs"]:
        return "expected 0 <= reached <= runs"
    if not 0 <= comparison["anchor_reached"] <= comparison["anchor_runs"]:
        return "expected 0 <= anchor_reached <= anchor_runs"
    # A ratio exactly when the anchor has a time: measured, with a run that reached the result.
    if (comparison["ratio"] is None) != (comparison["anchor_seconds_p50"] is None):
        return "expected a ratio exactly when anchor_seconds_p50 is a number"
    for key in ("anchor_seconds_p50", "ratio"):
        if comparison[key] is not None and comparison[key] <= 0:
            return f"expected {key} > 0 or null"
    if comparison["anchor_runs"] == 0 and not comparison["anchor"].startswith(
            "anchor not measured"):
        return "expected an anchor without runs to say \"anchor not measured\""
    return None


def main():
    args = sys.argv[1:]
    comparisons = "--comparisons" in args
    measured = "--measured" in args
    expected = [arg[len("--expect="):] for arg in args if arg.startswith("--expect=")]
    command = [arg for arg in args
               if not arg.startswith("--expect=") and arg not in ("--comparisons", "--measured")]
    run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         timeout=50, check=False)
    if run.returncode != 0:
        sys.exit(f"{command[0]} exited with {run.returncode}; stderr:\n{run.stderr}")
    try:
        parse = report.parse_comparisons if comparisons else report.parse_figures
        figures = parse(run.stdout)
    except ValueError as error:
        sys.exit(f"bad output: {error}")
    if not figures:
        sys.exit(f"no figure printed; stdout:\n{run.stdout}")
    names = [figure["name"] for figure in figures]
    if len(set(names)) != len(names):
        sys.exit(f"figure names repeat: {names}")
    missing = [name for name in expected if name not in names]
    if missing:
        sys.exit(f"figures missing: {missing}; printed: {names}")
    for figure in figures:
        problem = check_comparison(figure) if comparisons else check(figure)
        if not problem and measured and (figure["ratio"] is None or figure["anchor_runs"] == 0):
            problem = "expected the anchor measured, with a ratio"
        if problem:
            sys.exit(f"{figure['name']}: {problem}: {figure}")
    sys.stdout.write(run.stdout)


if __name__ == "__main__":
    main()
