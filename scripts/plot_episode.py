#!/usr/bin/python3
"""Draws episode traces (gymrpc-episode's CSVs) as the state and action space of one episode.

One column per trace (e.g. the PID's, a DQN's and a DDPG's, on the same seed), panels stacked
and sharing their axes across the columns:

    /usr/bin/python3 scripts/plot_episode.py pid.csv dqn.csv ddpg.csv \
        --labels "PID alone,DQN alone,DDPG alone" --out docs/episodes/elevator.png

The panels follow what the trace is, found from its info columns:
  elevator (info_pid_torque): car position against the setpoint; velocity and acceleration;
      the motor torque applied; the accumulated reward. The column's title gives the mean
      |position - setpoint| and the largest |acceleration| over the episode.
  pendulum on a cart (info_pid_force): pole angle and angular velocity; the cart's distance
      from the target and its velocity; the force applied; the accumulated reward.
  anything else: every observation element, the action, the accumulated reward.
Prints each trace's figures (the ones in the titles) on stdout, one line per trace.

Uses Debian's python3-matplotlib (installed by scripts/setup), hence /usr/bin/python3.
"""

import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # Files only: no display needed.
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)


def read_trace(path):
    """The columns of a trace CSV as lists of floats (empty cells as None)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no rows")
    return {key: [float(row[key]) if row[key] != "" else None for row in rows]
            for key in rows[0]}


def kind_of(trace):
    if "info_pid_torque" in trace:
        return "elevator"
    if "info_pid_force" in trace:
        return "pendulum_cart"
    return "generic"


def elevator_figures(trace):
    errors = [abs(p - s) for p, s in zip(trace["observation_1"][1:], trace["observation_0"][1:])]
    accelerations = [abs(a) for a in trace["observation_3"][1:]]
    return {"mean_error_m": sum(errors) / len(errors), "peak_acceleration": max(accelerations),
            "return": trace["return"][-1]}


def pendulum_cart_figures(trace):
    distances = [abs(d) for d in trace["observation_2"][1:]]
    return {"mean_distance_m": sum(distances) / len(distances),
            "max_angle_rad": max(abs(a) for a in trace["observation_0"][1:]),
            "return": trace["return"][-1], "steps": len(distances)}


def panels(kind, trace):
    """(ylabel, [(column, label), ...]) per panel, top to bottom."""
    if kind == "elevator":
        return [("position (m)", [("observation_0", "setpoint"), ("observation_1", "car")]),
                ("m/s, m/s²", [("observation_2", "velocity"), ("observation_3", "acceleration")]),
                ("torque (N m)", [("info_torque", "applied")]),
                ("accumulated reward", [("return", "return")])]
    if kind == "pendulum_cart":
        return [("pole", [("observation_0", "angle (rad)"),
                          ("observation_1", "angular velocity (rad/s)")]),
                ("cart", [("observation_2", "distance from target (m)"),
                          ("observation_3", "velocity (m/s)")]),
                ("force (N)", [("info_applied_force", "applied")]),
                ("accumulated reward", [("return", "return")])]
    observations = sorted((k for k in trace if k.startswith("observation_")),
                          key=lambda k: int(k.split("_")[1]))
    actions = sorted(k for k in trace if k.startswith("action_"))
    return [("observation", [(k, k) for k in observations]),
            ("action", [(k, k) for k in actions]),
            ("accumulated reward", [("return", "return")])]


def title_of(label, kind, figures):
    if kind == "elevator":
        return (f"{label}\nmean |error| {figures['mean_error_m'] * 100:.2f} cm, "
                f"peak |a| {figures['peak_acceleration']:.2f} m/s², return {figures['return']:.1f}")
    if kind == "pendulum_cart":
        return (f"{label}\nmean distance {figures['mean_distance_m']:.3f} m, "
                f"return {figures['return']:.1f} in {figures['steps']} steps")
    return label


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("traces", nargs="+", type=pathlib.Path)
    parser.add_argument("--labels", help="comma-separated titles, one per trace (file names)")
    parser.add_argument("--out", required=True, type=pathlib.Path)
    args = parser.parse_args(argv)
    labels = args.labels.split(",") if args.labels else [p.stem for p in args.traces]
    if len(labels) != len(args.traces):
        parser.error(f"{len(labels)} labels for {len(args.traces)} traces")
    traces = [read_trace(p) for p in args.traces]
    kinds = {kind_of(t) for t in traces}
    if len(kinds) != 1:
        parser.error(f"traces of different environments: {sorted(kinds)}")
    kind = kinds.pop()
    layout = panels(kind, traces[0])
    fig, axes = plt.subplots(len(layout), len(traces), sharex=True, sharey="row", squeeze=False,
                             figsize=(4.5 * len(traces), 2.2 * len(layout)))
    for column, (trace, label) in enumerate(zip(traces, labels)):
        figures = {"elevator": elevator_figures,
                   "pendulum_cart": pendulum_cart_figures}.get(kind, lambda t: {})(trace)
        print(f"{label}: " + " ".join(f"{k}={v:.6g}" for k, v in figures.items()))
        for row, (ylabel, series) in enumerate(layout):
            ax = axes[row][column]
            for key, name in series:
                values = trace.get(key)
                if values is None:
                    continue
                points = [(t, v) for t, v in zip(trace["time"], values) if v is not None]
                ax.plot([t for t, _ in points], [v for _, v in points], label=name, linewidth=1)
            if column == 0:
                ax.set_ylabel(ylabel)
            if len(series) > 1 and column == 0:
                ax.legend(fontsize="small", loc="best")
            ax.grid(alpha=0.3)
        axes[0][column].set_title(title_of(label, kind, figures), fontsize="medium")
        axes[-1][column].set_xlabel("time (s)" if kind == "elevator" else "step")
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
