#!/usr/bin/python3
"""The benchmark suite's report: reads the figures (JSON lines, bench/figure.h's schema), the
training-speed comparisons (JSON lines, training_speed_bench's) and env_step_bench's Google
Benchmark JSON, prints Markdown tables and writes the same as JSON.

    report.py --figures wire.jsonl --comparisons speed.jsonl --env-step env_step.json \
        --out bench/results.json

scripts/bench runs it; smoke_test.py reuses parse_figures to check a bench's output.
"""

import argparse
import datetime
import json
import os
import sys

# Every figure line has these; bench/figure.h documents them.
NUMBER_KEYS = ("p50", "p99", "baseline_p50", "baseline_p99", "ratio_p50", "ratio_p99", "samples")
BOOL_KEYS = ("higher_is_better", "single_value")
FIGURE_KEYS = ("name", "unit") + NUMBER_KEYS + BOOL_KEYS


# Every comparison line of training_speed_bench has these (bench/README.md).
COMPARISON_NUMBER_KEYS = ("runs", "reached", "training_seconds_p50", "training_seconds_max",
                          "wall_seconds_p50", "steps_p50", "steps_per_second_p50", "result_p50",
                          "anchor_runs", "anchor_reached", "target_ratio")
# A number, or null when the anchor was not measured (or none of its runs reached the result).
COMPARISON_OPTIONAL_NUMBER_KEYS = ("anchor_seconds_p50", "anchor_result_p50", "ratio")
COMPARISON_KEYS = (("name", "task", "result_unit", "kernels", "anchor") + COMPARISON_NUMBER_KEYS
                   + COMPARISON_OPTIONAL_NUMBER_KEYS)


def parse_comparisons(text):
    """The comparisons of training_speed_bench's stdout; ValueError on a bad line."""
    comparisons = parse_lines(text, COMPARISON_KEYS, COMPARISON_NUMBER_KEYS, ())
    for comparison in comparisons:
        for key in COMPARISON_OPTIONAL_NUMBER_KEYS:
            value = comparison[key]
            if value is not None and (not isinstance(value, (int, float))
                                      or isinstance(value, bool)):
                raise ValueError(f"{comparison['name']}: {key} is not a number or null")
    return comparisons


def parse_figures(text):
    """The figures of a bench's stdout, one JSON object a line; ValueError on a bad line."""
    return parse_lines(text, FIGURE_KEYS, NUMBER_KEYS, BOOL_KEYS)


def parse_lines(text, keys, number_keys, bool_keys):
    """One JSON object a line, each with `keys`; ValueError on a bad line."""
    figures = []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            figure = json.loads(line)
        except json.JSONDecodeError as error:
            raise ValueError(f"line {number} is not JSON ({error}): {line!r}") from None
        if not isinstance(figure, dict):
            raise ValueError(f"line {number} is not a JSON object: {line!r}")
        missing = [key for key in keys if key not in figure]
        if missing:
            raise ValueError(f"line {number} lacks {', '.join(missing)}: {line!r}")
        for key in number_keys:
            if not isinstance(figure[key], (int, float)) or isinstance(figure[key], bool):
                raise ValueError(f"line {number}: {key} is not a number: {line!r}")
        for key in bool_keys:
            if not isinstance(figure[key], bool):
                raise ValueError(f"line {number}: {key} is not true or false: {line!r}")
        figures.append(figure)
    return figures


def parse_env_step(text):
    """env_step_bench's BM_Step results as {name, unit: us, cpu_time, real_time, iterations}."""
    to_us = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
    steps = []
    for run in json.loads(text)["benchmarks"]:
        if not run["name"].startswith("BM_Step/") or run.get("error_occurred"):
            continue
        if run.get("run_type", "iteration") != "iteration":
            continue
        scale = to_us[run["time_unit"]]
        steps.append({
            "name": "env_step/" + run["name"][len("BM_Step/"):],
            "unit": "us",
            "cpu_time": run["cpu_time"] * scale,
            "real_time": run["real_time"] * scale,
            "iterations": run["iterations"],
        })
    return steps


def first_value(path, key, separator):
    """The value of the first line of `path` that starts with `key`, or None."""
    try:
        with open(path) as lines:
            for line in lines:
                if line.startswith(key):
                    return line.split(separator, 1)[1].strip().strip('"')
    except OSError:
        pass
    return None


def machine():
    cores = os.cpu_count()
    cpu = first_value("/proc/cpuinfo", "model name", ":") or "unknown CPU"
    name = first_value("/etc/os-release", "PRETTY_NAME=", "=") or "unknown OS"
    return f"{cpu}, {cores} cores, {name}"


def show(value, unit):
    unit = {"us": "µs"}.get(unit, unit)
    digits = 3 if abs(value) < 1 else 2 if abs(value) < 10 else 1 if abs(value) < 100 else 0
    return f"{value:.{digits}f} {unit}"


def show_ratio(ratio):
    # Memory per environment against a whole server is a small fraction: keep its digits.
    return f"{ratio:.2f}x" if abs(ratio) >= 0.1 else f"{ratio:.2g}x"


def goal(figure, ratio):
    """The target column: "≤ 2x: met", "≥ 0.8x: missed", or a dash without a target, with the
    figure's target_note after it ("— (gRPC's floor)") when it has one."""
    target = figure.get("target_ratio_p50")
    if target is None:
        note = figure.get("target_note")
        return f"— ({note})" if note else "—"
    if figure["higher_is_better"]:
        return f"≥ {target:g}x: {'met' if ratio >= target else 'missed'}"
    return f"≤ {target:g}x: {'met' if ratio <= target else 'missed'}"


def markdown(report):
    lines = [
        f"{report['date']}, {report['machine']}, load average {report['load_average']}",
        "",
        "| figure | value | baseline | ratio | target |",
        "|---|---|---|---|---|",
    ]
    notes = []
    for figure in report["figures"]:
        # A single value is its own p50 and p99: one row, without the suffix.
        stats = ("p50",) if figure["single_value"] else ("p50", "p99")
        for stat in stats:
            ratio = figure[f"ratio_{stat}"]
            label = figure["name"] if figure["single_value"] else f"{figure['name']} {stat}"
            target = goal(figure, ratio) if stat == "p50" else "—"
            lines.append(f"| {label} | {show(figure[stat], figure['unit'])} | "
                         f"{show(figure[f'baseline_{stat}'], figure['unit'])} | "
                         f"{show_ratio(ratio)} | {target} |")
        samples = "" if figure["single_value"] else f"{figure['samples']} samples a side; "
        notes.append(f"- {figure['name']}: {samples}baseline: "
                     f"{figure.get('baseline', 'not described')}")
    for step in report["env_step"]:
        lines.append(f"| {step['name']} (in-process, CPU time) | "
                     f"{show(step['cpu_time'], step['unit'])} | — | — | — |")
    if report["env_step"]:
        notes.append("- env_step/*: env_step_bench's BM_Step, mean CPU time of one step "
                     "(episode resets included), no server and no network")
    return "\n".join(lines + [""] + notes + comparison_markdown(report["comparisons"])) + "\n"


def comparison_markdown(comparisons):
    """The training-speed table: gymrpc's medians beside the anchor's, measured in the same run."""
    if not comparisons:
        return []
    lines = [
        "",
        "| training | gymrpc: training time p50 (max) | steps/s p50 | result p50 (reached) "
        "| anchor: time p50 (reached) | ratio | target |",
        "|---|---|---|---|---|---|---|",
    ]
    notes = []
    for c in comparisons:
        if c["ratio"] is None:
            anchor, ratio, target = "not measured", "—", f"≤ {c['target_ratio']:g}x: —"
            if c["anchor_runs"]:
                anchor = f"none reached ({c['anchor_reached']}/{c['anchor_runs']})"
        else:
            met = "met" if c["ratio"] <= c["target_ratio"] else "missed"
            anchor = (f"{c['anchor_seconds_p50']:.3g} s "
                      f"({c['anchor_reached']}/{c['anchor_runs']})")
            ratio, target = show_ratio(c["ratio"]), f"≤ {c['target_ratio']:g}x: {met}"
        lines.append(
            f"| {c['name']} | {c['training_seconds_p50']:.2f} s ({c['training_seconds_max']:.2f}"
            f" s) | {c['steps_per_second_p50']:.0f} | {c['result_p50']:.6g} "
            f"({c['reached']}/{c['runs']}) | {anchor} | {ratio} | {target} |")
        anchor_result = ("" if c["anchor_result_p50"] is None
                         else f", its result p50: {c['anchor_result_p50']:.6g}")
        notes.append(f"- {c['name']}: {c['task']}; result: {c['result_unit']}; training time "
                     f"without the evaluations (wall time with them, p50: "
                     f"{c['wall_seconds_p50']:.2f} s); kernels: {c['kernels']}; anchor: "
                     f"{c['anchor']}{anchor_result}")
    return lines + [""] + notes


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figures", action="append", default=[],
                        help="a file of figures, one JSON object a line (repeatable)")
    parser.add_argument("--comparisons", action="append", default=[],
                        help="a file of training_speed_bench's comparisons (repeatable)")
    parser.add_argument("--env-step", help="env_step_bench --benchmark_format=json output")
    parser.add_argument("--out", help="where to write the report as JSON")
    parser.add_argument("--load-average",
                        help="the load average when the run began (default: now, at the end)")
    args = parser.parse_args()

    figures = []
    for path in args.figures:
        with open(path) as f:
            figures += parse_figures(f.read())
    comparisons = []
    for path in args.comparisons:
        with open(path) as f:
            comparisons += parse_comparisons(f.read())
    env_step = []
    if args.env_step:
        with open(args.env_step) as f:
            env_step = parse_env_step(f.read())
    report = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": machine(),
        "load_average": (args.load_average
                         or " ".join(f"{load:.2f}" for load in os.getloadavg())),
        "figures": figures,
        "comparisons": comparisons,
        "env_step": env_step,
    }
    if args.out:
        with open(args.out, "w") as f:
            json.dump(report, f, indent=2)
            f.write("\n")
    sys.stdout.write(markdown(report))


if __name__ == "__main__":
    main()
