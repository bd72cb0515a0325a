#!/usr/bin/env python3
"""A random agent on Taxi-v3 over gRPC, in Python: the twin of random_agent.cc.

It makes the environment, resets it with a seed, steps random actions until
the episode ends, renders it as text and closes it, talking to the server
through the stubs that the build generates from proto/ (there is no Python
client library yet). Start a server first (scripts/run), then:

    PYTHONPATH=build/python /usr/bin/python3 examples/random_agent.py \
        [--target=127.0.0.1:50051] [--env=Taxi-v3] [--seed=42] [--token_file=FILE]

With --token_file (for a server started with --auth_token_file), every call
carries the file's first token as `authorization: Bearer <token>` metadata.

The actions are drawn as the C++ agent draws them, from
np.random.default_rng(seed), so both agents play the same episode.
"""

import argparse
import sys

import grpc
import numpy as np

from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc, tensor_pb2

# Every call gets a deadline, so a stuck server or network fails the call
# instead of hanging the agent.
TIMEOUT_SECONDS = 10.0

# For each dtype on the wire, the Tensor field holding its values and the numpy
# dtype it becomes.
TENSOR_FIELDS = {
    tensor_pb2.DTYPE_FLOAT32: ("float32_values", np.float32),
    tensor_pb2.DTYPE_FLOAT64: ("float64_values", np.float64),
    tensor_pb2.DTYPE_INT32: ("int32_values", np.int32),
    tensor_pb2.DTYPE_INT64: ("int64_values", np.int64),
    tensor_pb2.DTYPE_BOOL: ("bool_values", np.bool_),
}


def to_numpy(tensor):
    """Returns a Tensor message as a numpy array (0-d for a scalar)."""
    if tensor.dtype == tensor_pb2.DTYPE_UINT8:
        values = np.frombuffer(tensor.uint8_values, dtype=np.uint8)
    else:
        field, dtype = TENSOR_FIELDS[tensor.dtype]
        values = np.array(getattr(tensor, field), dtype=dtype)
    return values.reshape(tuple(tensor.shape))


def to_tensor(value):
    """Returns a numpy value (array or scalar) as a Tensor message."""
    array = np.asarray(value)
    for dtype, (field, numpy_dtype) in TENSOR_FIELDS.items():
        if array.dtype == numpy_dtype:
            tensor = tensor_pb2.Tensor(dtype=dtype, shape=array.shape)
            getattr(tensor, field).extend(array.ravel().tolist())
            return tensor
    raise TypeError(f"no Tensor dtype for numpy dtype {array.dtype}")


def describe(space):
    """Names a Space message as Gymnasium prints it, e.g. Discrete(500)."""
    kind = space.WhichOneof("space")
    if kind == "discrete":
        start = space.discrete.start
        suffix = f", start={start}" if start else ""
        return f"Discrete({space.discrete.n}{suffix})"
    if kind == "multi_discrete":
        return f"MultiDiscrete({list(space.multi_discrete.nvec)})"
    return f"Box(shape={tuple(space.box.shape)})"


def sample(space, rng):
    """Draws a random element of a Space message, as Space::Sample in C++ does.

    Box actions are drawn uniformly between their bounds, which action spaces
    have (unbounded ones are observation spaces).
    """
    kind = space.WhichOneof("space")
    if kind == "discrete":
        return np.int64(space.discrete.start + rng.integers(space.discrete.n))
    if kind == "multi_discrete":
        nvec = np.array(space.multi_discrete.nvec, dtype=np.int64)
        starts = np.array(space.multi_discrete.starts or [0] * len(nvec))
        return starts + np.array([rng.integers(n) for n in nvec])
    box = space.box
    dtype = np.float64 if box.dtype == tensor_pb2.DTYPE_FLOAT64 else np.float32
    values = rng.uniform(np.array(box.low), np.array(box.high))
    return values.reshape(tuple(box.shape)).astype(dtype)


def read_token(path):
    """The first token of a token file: blank lines and '#' lines skipped."""
    with open(path) as tokens:
        for line in tokens:
            token = line.strip()
            if token and not token.startswith("#"):
                return token
    raise ValueError(f"the token file {path} has no token")


def play(stub, env_id, seed, metadata=()):
    """Plays one episode of random actions and prints what happens.

    `metadata` goes with every call (the bearer token, when there is one).
    """
    call = {"timeout": TIMEOUT_SECONDS, "metadata": metadata}
    made = stub.Make(
        env_service_pb2.MakeRequest(env_id=env_id, render_mode="ansi"), **call)
    handle, spec = made.handle, made.spec
    print(f"{env_id}: observations {describe(spec.observation_space)}, "
          f"actions {describe(spec.action_space)}")

    reset = stub.Reset(env_service_pb2.ResetRequest(handle=handle, seed=seed),
                       **call)
    print(f"reset(seed={seed}) -> {to_numpy(reset.observation)}")
    render = env_service_pb2.RenderRequest(handle=handle)
    print(stub.Render(render, **call).ansi, end="")

    rng = np.random.default_rng(seed)
    episode_return = 0.0
    steps = 0
    done = False
    while not done:
        action = to_tensor(sample(spec.action_space, rng))
        step = stub.Step(
            env_service_pb2.StepRequest(handle=handle, action=action), **call)
        episode_return += step.reward
        steps += 1
        done = step.terminated or step.truncated
    print(stub.Render(render, **call).ansi, end="")
    ending = "terminated" if step.terminated else "truncated"
    print(f"episode ended after {steps} steps ({ending}), "
          f"return {episode_return:g}")

    stub.Close(env_service_pb2.CloseRequest(handle=handle), **call)


def main():
    """Parses the flags, plays an episode, and turns RPC errors into exit 1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default="127.0.0.1:50051",
                        help="the server's host:port")
    parser.add_argument("--env", default="Taxi-v3",
                        help="the environment id to make")
    parser.add_argument("--seed", type=int, default=42,
                        help="seeds the reset and the random actions")
    parser.add_argument("--token_file",
                        help="the token for a server started with "
                             "--auth_token_file (the file's first token)")
    args = parser.parse_args()
    metadata = ()
    if args.token_file:
        metadata = (("authorization", f"Bearer {read_token(args.token_file)}"),)

    with grpc.insecure_channel(args.target) as channel:
        try:
            play(env_service_pb2_grpc.EnvServiceStub(channel), args.env,
                 args.seed, metadata)
        except grpc.RpcError as error:
            print(f"{args.env} on {args.target} failed: "
                  f"{error.code().name}: {error.details()}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
