#!/usr/bin/python3
"""Smoke test of a figure bench (ctest bench.wire_latency_smoke): runs it with the arguments
given, and checks that it exits 0 and prints at least one figure, each a valid JSON object with
every key of bench/figure.h's schema and sane values. Asserts nothing about time.

    smoke_test.py build/bench/wire_latency_bench --samples=200 --warmup=20 --block=50
"""

import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402  (after the path)


def main():
    command = sys.argv[1:]
    run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         timeout=50, check=False)
    if run.returncode != 0:
        sys.exit(f"{command[0]} exited with {run.returncode}; stderr:\n{run.stderr}")
    try:
        figures = report.parse_figures(run.stdout)
    except ValueError as error:
        sys.exit(f"bad output: {error}")
    if not figures:
        sys.exit(f"no figure printed; stdout:\n{run.stdout}")
    names = [figure["name"] for figure in figures]
    if len(set(names)) != len(names):
        sys.exit(f"figure names repeat: {names}")
    for figure in figures:
        for side in ("", "baseline_"):
            if not 0 < figure[f"{side}p50"] <= figure[f"{side}p99"]:
                sys.exit(f"{figure['name']}: expected 0 < {side}p50 <= {side}p99: {figure}")
        if figure["samples"] <= 0:
            sys.exit(f"{figure['name']}: no samples: {figure}")
    sys.stdout.write(run.stdout)


if __name__ == "__main__":
    main()
