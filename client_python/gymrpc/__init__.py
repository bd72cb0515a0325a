"""gymrpc: environments served by a gymrpc-server, with Gymnasium's API, from Python.

    import gymrpc

    env = gymrpc.make("Taxi-v3", target="127.0.0.1:50051", render_mode="ansi")
    observation, info = env.reset(seed=42)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
    env.close()

`make` and `make_vec` mirror gymnasium.make and gymnasium.make_vec; with gymnasium installed,
the environments are gymnasium.Env / gymnasium.vector.VectorEnv objects with gymnasium.spaces
(`GYMNASIUM` says whether it is), otherwise gymrpc's own classes with the same API. A failed
call raises gymrpc.Error, carrying the gRPC status `code` and the server's `details`.

The generated stubs of the contract (proto/gymrpc/v1) are gymrpc.v1, built beside this
package.
"""

from gymrpc.compat import GYMNASIUM, AutoresetMode
from gymrpc.connection import (DEFAULT_TARGET, DEFAULT_TIMEOUT_SECONDS, Connection, list_envs,
                               read_token_file)
from gymrpc.errors import (DeadlineExceededError, Error, FailedPreconditionError,
                           InvalidArgumentError, NotFoundError, PermissionDeniedError,
                           ResourceExhaustedError, UnauthenticatedError, UnavailableError)
from gymrpc.remote_env import RemoteEnv, make
from gymrpc.spec import EnvSpec, KwargSpec
from gymrpc.vector_env import RemoteVectorEnv, make_vec

__all__ = [
    "AutoresetMode", "Connection", "DEFAULT_TARGET", "DEFAULT_TIMEOUT_SECONDS",
    "DeadlineExceededError", "EnvSpec", "Error", "FailedPreconditionError", "GYMNASIUM",
    "InvalidArgumentError", "KwargSpec", "NotFoundError", "PermissionDeniedError",
    "RemoteEnv", "RemoteVectorEnv", "ResourceExhaustedError", "UnauthenticatedError",
    "UnavailableError", "list_envs", "make", "make_vec", "read_token_file",
]
