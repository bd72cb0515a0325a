#!/usr/bin/python3
"""The Python client's figures (bench/figure.h's JSON lines), each against a baseline of the
same run:

- python_stream_step/CartPole-v1: RemoteEnv.step on its Session stream (the default) against a
  bare grpcio echo stream of the same message sizes, from the same Python, to the C++ echo
  server (bench/grpc_echo_server): gRPC's Python floor. Target 2x.
- python_unary_step/CartPole-v1: RemoteEnv.step with streaming=False against grpcio's unary
  echo of the same sizes. No target: unary calls, for comparison.
- sb3_dqn_training/CartPole-v1: Stable-Baselines3's DQN (the anchors' sb3_dqn_cartpole.py, rl-zoo's
  settings, seed 0) trained over the wire against the same run in-process, its training time
  without the evaluations. Target 1.2x. The remote CartPole runs physics="gymnasium" and the
  in-process one on a numpy with the C library's cos and sin (NPY_DISABLE_CPU_FEATURES where
  the CPU has AVX-512), so both runs see the same transitions and learn the same, and the ratio
  is what the wire costs. Only with the anchors (<repo>/../shared/anchors) and torch; otherwise
  the line "anchor not measured" on stderr says why.

    python_step_bench.py --server=build/server/gymrpc-server \
        --echo_server=build/bench/grpc_echo_server [--samples=4000] [--block=200] [--sb3=1]

The step samples alternate in blocks between subject and baseline (as bench/interleave.h does),
so the machine's load slows both alike. The echo's Python stubs are generated from
bench/echo.proto into a temporary directory with protoc and grpc_python_plugin.
"""

import argparse
import json
import math
import os
import pathlib
import queue
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BENCH = pathlib.Path(__file__).resolve().parent
REPO = BENCH.parent
ANCHORS = REPO.parent / "shared" / "anchors"
START_TIMEOUT_SECONDS = 30
SB3_TIMEOUT_SECONDS = 3600


def percentile(samples, p):
    """Nearest rank, as bench/percentiles.h: a time that was measured."""
    ordered = sorted(samples)
    return ordered[max(0, math.ceil(p / 100 * len(ordered)) - 1)]


def figure(name, subject, baseline, baseline_text, target=None, note=None, unit="us",
           single_value=False):
    p50, p99 = (subject, subject) if single_value else (percentile(subject, 50),
                                                         percentile(subject, 99))
    b50, b99 = (baseline, baseline) if single_value else (percentile(baseline, 50),
                                                          percentile(baseline, 99))
    return {"name": name, "unit": unit, "p50": p50, "p99": p99, "baseline_p50": b50,
            "baseline_p99": b99, "ratio_p50": p50 / b50 if b50 else 0.0,
            "ratio_p99": p99 / b99 if b99 else 0.0,
            "samples": 1 if single_value else len(subject), "baseline": baseline_text,
            "target_ratio_p50": target, "target_note": note, "higher_is_better": False,
            "single_value": single_value}


class Process:
    """A server process that prints "... listening on HOST:PORT" first, stopped by SIGTERM."""

    def __init__(self, command):
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE)
        output = b""
        deadline = time.monotonic() + START_TIMEOUT_SECONDS
        while b"\n" not in output:
            left = deadline - time.monotonic()
            chunk = (os.read(self.process.stdout.fileno(), 4096)
                     if left > 0 and select.select([self.process.stdout], [], [], left)[0]
                     else b"")
            if not chunk:
                self.stop()
                raise RuntimeError(f"{command[0]} did not report listening: {output!r}")
            output += chunk
        self.target = output.split(b"\n", 1)[0].decode().rsplit(" ", 1)[1]

    def stop(self):
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(timeout=START_TIMEOUT_SECONDS)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.process.stdout.close()


def echo_stubs(directory):
    """Generates bench/echo.proto's Python stubs into `directory` and imports them."""
    protoc, plugin = shutil.which("protoc"), shutil.which("grpc_python_plugin")
    if not (protoc and plugin):
        sys.exit("python_step_bench: protoc and grpc_python_plugin are needed (scripts/setup)")
    subprocess.run([protoc, f"-I{BENCH}", f"--python_out={directory}", f"--grpc_out={directory}",
                    f"--plugin=protoc-gen-grpc={plugin}", "echo.proto"], check=True)
    sys.path.insert(0, str(directory))
    import echo_pb2  # noqa: E402
    import echo_pb2_grpc  # noqa: E402
    return echo_pb2, echo_pb2_grpc


def echo_message(echo_pb2, size, reply_size):
    """An EchoMessage of `size` serialized bytes asking for a reply of `reply_size`."""
    for filler in range(size + 1):
        message = echo_pb2.EchoMessage(payload=b"x" * filler, reply_bytes=reply_size)
        if message.ByteSize() >= size:
            return message
    raise ValueError(f"no echo message of {size} bytes")


def interleave(subject, baseline, samples, block, warmup):
    """Times subject() and baseline() in alternating blocks; their times in microseconds."""
    for _ in range(warmup):
        subject()
        baseline()
    times = ([], [])
    clock = time.perf_counter
    order = ((subject, times[0]), (baseline, times[1]))
    turn = 0
    while len(times[0]) < samples:
        for run, out in (order if turn % 2 == 0 else order[::-1]):
            for _ in range(block):
                start = clock()
                run()
                out.append((clock() - start) * 1e6)
        turn += 1
    return times[0][:samples], times[1][:samples]


def step_figures(gymrpc, echo_pb2, echo_pb2_grpc, env_target, echo_target, args):
    import grpc

    from gymrpc import tensors
    from gymrpc.v1 import env_service_pb2, tensor_pb2

    figures = []
    channel = grpc.insecure_channel(echo_target)
    echo = echo_pb2_grpc.EchoStub(channel)
    for streaming in (True, False):
        # No time limit, and a policy that keeps the pole up for thousands of steps: a reset
        # (timed with the step that needed it) is rare.
        env = gymrpc.make("CartPole-v1", env_target, streaming=streaming, max_episode_steps=-1)
        observation, _ = env.reset(seed=0)
        state = {"observation": observation}

        def step():
            # On Python floats: numpy's scalar arithmetic would cost more than the step's own
            # Python.
            x, x_dot, theta, theta_dot = state["observation"].tolist()
            push = 0.05 * x + 0.1 * x_dot + theta + 0.5 * theta_dot > 0
            observation, _, terminated, _, _ = env.step(1 if push else 0)
            state["observation"] = env.reset()[0] if terminated else observation

        action = tensor_pb2.Tensor(dtype=tensor_pb2.DTYPE_INT64, int64_values=[1])
        response = env_service_pb2.StepResponse(reward=1.0)
        response.observation.CopyFrom(tensors.from_numpy(observation))
        if streaming:
            sizes = (env_service_pb2.SessionRequest(step=env_service_pb2.StepRequest(
                        handle=env.handle, action=action)).ByteSize(),
                     env_service_pb2.SessionResponse(step=response).ByteSize())
            message = echo_message(echo_pb2, *sizes)
            requests = queue.SimpleQueue()
            answers = echo.Stream(iter(requests.get, None))

            def baseline():
                requests.put(message)
                next(answers)
        else:
            sizes = (env_service_pb2.StepRequest(handle=env.handle, action=action).ByteSize(),
                     response.ByteSize())
            message = echo_message(echo_pb2, *sizes)

            def baseline():
                echo.Unary(message)
        subject_us, baseline_us = interleave(step, baseline, args.samples, args.block,
                                             args.warmup)
        if streaming:
            requests.put(None)
            answers.cancel()
            figures.append(figure(
                "python_stream_step/CartPole-v1", subject_us, baseline_us,
                f"grpcio echo stream from Python to the C++ echo server, {sizes[0]} B out, "
                f"{sizes[1]} B back (gRPC's Python floor)", target=2))
        else:
            figures.append(figure(
                "python_unary_step/CartPole-v1", subject_us, baseline_us,
                f"grpcio unary echo from Python to the C++ echo server, {sizes[0]} B out, "
                f"{sizes[1]} B back", note="unary calls, beside the stream"))
        env.close()
    channel.close()
    return figures


def sb3_figure(env_target):
    """SB3's DQN over the wire against in-process, or None (and why, on stderr)."""
    script = ANCHORS / "sb3_dqn_cartpole.py"
    if not script.is_file() or not (ANCHORS / "python" / "stable_baselines3").is_dir():
        print(f"python_step_bench: sb3_dqn_training/CartPole-v1: anchor not measured (no "
              f"{script})", file=sys.stderr)
        return None
    if subprocess.run([sys.executable, "-c", "import torch"], capture_output=True).returncode:
        print("python_step_bench: sb3_dqn_training/CartPole-v1: anchor not measured (no torch: "
              "Debian's python3-torch)", file=sys.stderr)
        return None
    from numpy.core._multiarray_umath import __cpu_features__ as features

    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join(
        [str(ANCHORS / "python"), str(BENCH), environment.get("PYTHONPATH", "")])
    environment["GYMRPC_BENCH_TARGET"] = env_target
    if features.get("AVX512_SKX"):
        environment["NPY_DISABLE_CPU_FEATURES"] = "AVX512_SKX"
    results = {}
    for where, extra in (("in-process", []), ("over the wire",
                                              ["--make=python_sb3_make:cart_pole"])):
        print(f"python_step_bench: SB3 DQN CartPole-v1 {where}", file=sys.stderr)
        run = subprocess.run([sys.executable, str(script), "--seed=0", *extra],
                             capture_output=True, text=True, env=environment,
                             timeout=SB3_TIMEOUT_SECONDS, check=True)
        results[where] = json.loads(run.stdout.strip().splitlines()[-1])
    wire, local = results["over the wire"], results["in-process"]
    return figure(
        "sb3_dqn_training/CartPole-v1", wire["training_seconds"], local["training_seconds"],
        f"Stable-Baselines3 2.7.1 DQN, rl-zoo settings, seed 0, {local['steps']} steps, "
        f"in-process on Gymnasium 1.2.3 (over the wire: greedy 475 at "
        f"{wire['steps_to_475']} steps, final {wire['final_mean_return_20']}; in-process: "
        f"{local['steps_to_475']}, {local['final_mean_return_20']})",
        target=1.2, unit="s", single_value=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", required=True, help="the gymrpc-server binary")
    parser.add_argument("--echo_server", required=True, help="bench/grpc_echo_server's binary")
    parser.add_argument("--samples", type=int, default=4000, help="timed steps of each side")
    parser.add_argument("--block", type=int, default=200, help="steps in a row of one side")
    parser.add_argument("--warmup", type=int, default=300, help="untimed steps of each side")
    parser.add_argument("--sb3", type=int, default=1, help="0 skips the SB3 DQN comparison")
    args = parser.parse_args()

    import gymrpc  # after argparse, so that --help needs no stubs

    server = Process([args.server, "--host=127.0.0.1", "--port=0"])
    echo_server = Process([args.echo_server])
    try:
        with tempfile.TemporaryDirectory() as directory:
            echo_pb2, echo_pb2_grpc = echo_stubs(pathlib.Path(directory))
            figures = step_figures(gymrpc, echo_pb2, echo_pb2_grpc, server.target,
                                   echo_server.target, args)
        if args.sb3:
            sb3 = sb3_figure(server.target)
            if sb3 is not None:
                figures.append(sb3)
    finally:
        echo_server.stop()
        server.stop()
    for line in figures:
        print(json.dumps(line))


if __name__ == "__main__":
    main()
