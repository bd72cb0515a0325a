"""gymrpc: environments served by a gymrpc-server, with Gymnasium's API, from Python.

    import gymrpc

    env = gymrpc.make("Taxi-v3", target="127.0.0.1:50051", render_mode="ansi")
    observation, info = env.reset(seed=42)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
    env.close()

`make` and `make_vec` mirror gymnasium.make and gymnasium.make_vec; with gymnasium installed,
the environments are gymnasium.Env / gymnasium.vector.VectorEnv objects with gymnasium.spaces
and gymnasium EnvSpecs (`GYMNASIUM` says whether it is), and `register` puts the server's ids
in Gymnasium's registry (gymnasium.make("gymrpc/CartPole-v1")); otherwise gymrpc's own classes
with the same API. A failed call raises gymrpc.Error, carrying the gRPC status `code` and the
server's `details`.

The generated stubs of the contract (proto/gymrpc/v1) are gymrpc.v1, part of the package.

Fork safety: gRPC's default poller (epoll) keeps one epoll set per process, which a forked child
shares with its parent, so that each process may be woken for the other's sockets and miss its
own: a child of AsyncVectorEnv or SubprocVecEnv (start method fork) then waits hundreds of
milliseconds a step. The poll() poller keeps no such state, so gymrpc selects it, before gRPC
starts, unless GRPC_POLL_STRATEGY is already set (set it before importing gymrpc to choose
another). It applies to every gRPC channel of the process, and takes effect only when gymrpc is
imported before any gRPC channel or server is made.
"""

import os

os.environ.setdefault("GRPC_POLL_STRATEGY", "poll")

# pylint: disable=wrong-import-position
from gymrpc.compat import GYMNASIUM, AutoresetMode  # noqa: E402
from gymrpc.connection import (DEFAULT_TARGET, DEFAULT_TIMEOUT_SECONDS,  # noqa: E402
                               Connection, list_envs, read_token_file)
from gymrpc.errors import (DeadlineExceededError, Error, FailedPreconditionError,  # noqa: E402
                           InvalidArgumentError, NotFoundError, PermissionDeniedError,
                           ResourceExhaustedError, UnauthenticatedError, UnavailableError)
from gymrpc.registration import register  # noqa: E402
from gymrpc.remote_env import RemoteEnv, make  # noqa: E402
from gymrpc.spec import EnvSpec, KwargSpec  # noqa: E402
from gymrpc.vector_env import RemoteVectorEnv, make_vec  # noqa: E402

__all__ = [
    "AutoresetMode", "Connection", "DEFAULT_TARGET", "DEFAULT_TIMEOUT_SECONDS",
    "DeadlineExceededError", "EnvSpec", "Error", "FailedPreconditionError", "GYMNASIUM",
    "InvalidArgumentError", "KwargSpec", "NotFoundError", "PermissionDeniedError",
    "RemoteEnv", "RemoteVectorEnv", "ResourceExhaustedError", "UnauthenticatedError",
    "UnavailableError", "list_envs", "make", "make_vec", "read_token_file", "register",
]
