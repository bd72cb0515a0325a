"""Making an environment again after its server went away (a restart, a crash, a broken link).

RemoteEnv.reconnect and RemoteVectorEnv.reconnect share this, as the C++ client's
RemakeWhenServerAnswers serves its RemoteEnv and RemoteVectorEnv, with the same backoff: 0.25 s
growing 1.6 times to 5 s, each wait ±20% (so that many trainers do not retry in step).
"""

from __future__ import annotations

import random
import time
from typing import Any

import grpc

from gymrpc import errors
from gymrpc.connection import Connection
from gymrpc.v1 import env_service_pb2

INITIAL_BACKOFF_SECONDS = 0.25
BACKOFF_MULTIPLIER = 1.6
MAX_BACKOFF_SECONDS = 5.0
JITTER = 0.2
DEFAULT_RECONNECT_SECONDS = 60.0

# Failures that mean the server is not there (yet): worth another attempt.
_SERVER_AWAY = (errors.UnavailableError, errors.DeadlineExceededError)


def remake(connection: Connection, old_handle: str, request: Any, description: str,
           timeout: float) -> Any:
    """Returns the MakeResponse of `request`, sent once the server answers.

    Each attempt first closes `old_handle` until the server has answered for it (a server that
    did not restart still holds the old environment, which would count against its limits; a
    restarted one answers NOT_FOUND), then makes the environment, bound to the connection's
    lease (a new one after a restart). UNAVAILABLE and
    DEADLINE_EXCEEDED are tried again after the next wait, which ends early once the channel
    connects; any other error (a server that refuses the environment) is raised as it is.
    DeadlineExceededError, naming the last failure, once `timeout` seconds have passed.
    """
    if timeout <= 0:
        raise ValueError(f"timeout is how many seconds to wait for the server, > 0; got {timeout}")
    deadline = time.monotonic() + timeout
    delay = INITIAL_BACKOFF_SECONDS
    released = not old_handle
    for attempt in range(1, 1_000_000):
        try:
            if not released:
                try:
                    connection.call("Close", env_service_pb2.CloseRequest(handle=old_handle),
                                    description)
                except errors.NotFoundError:
                    pass
                released = True
            return connection.make(request, description)
        except _SERVER_AWAY as error:
            last = error
        left = deadline - time.monotonic()
        if left <= 0:
            raise errors.make_error(
                grpc.StatusCode.DEADLINE_EXCEEDED,
                f"the server did not answer within {timeout:g} s ({attempt} attempts; the last: "
                f"{last.code.name}: {last.details}); start it again, or allow a longer wait "
                "(reconnect(timeout=...))", description, connection.target, connection.timeout)
        connection.wait_for_ready(min(delay * (1 + JITTER * random.uniform(-1, 1)), left))
        delay = min(delay * BACKOFF_MULTIPLIER, MAX_BACKOFF_SECONDS)
    raise AssertionError("unreachable")
