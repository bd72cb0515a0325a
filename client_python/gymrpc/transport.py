"""How an environment's reset, step and render reach the server: unary calls, or a Session stream.

StreamTransport, the default, sends each request on one Session stream bound to the environment
(EnvService.Session), so a step costs one message each way with no call set up per step: the
cost of gRPC's own stream, which is what `scripts/bench` holds it against. UnaryTransport makes
one unary call per request, as the C++ client's unary transport does. Both answer with the
unary call's response message, or raise the gymrpc.Error the unary call would have raised.

A stream answers without a per-message deadline of gRPC's, so a watchdog thread of the process
cancels a stream whose answer is later than the connection's timeout, which then fails as a
unary call would: DeadlineExceededError. Streams are per process, like channels: a forked child
opens its own at its first request.

Steps, the calls that count, go through one StepRequest per environment (`step_request`), which
the caller fills in place and `step()` sends: no message is built or copied per step. Reusing it
is safe because a step's answer comes only after its request was serialized and sent.
"""

from __future__ import annotations

import os
import queue
import threading
import time
import weakref
from typing import Any

import grpc

from gymrpc import errors
from gymrpc.connection import Connection
from gymrpc.v1 import env_service_pb2

# The unary method of each kind of request (the SessionRequest field of the same name).
_UNARY = {"reset": "Reset", "step": "Step", "render": "Render", "vector_reset": "VectorReset",
          "vector_step": "VectorStep"}


class UnaryTransport:
    """One unary call per request."""

    def __init__(self, connection: Connection):
        self._connection = connection
        self.step_request = env_service_pb2.StepRequest()

    def call(self, kind: str, request: Any, description: str) -> Any:
        return self._connection.call(_UNARY[kind], request, description)

    def step(self, description: str) -> env_service_pb2.StepResponse:
        """Sends step_request as it stands."""
        return self._connection.call("Step", self.step_request, description)

    def close(self) -> None:
        """Nothing to end."""


class _Stream:
    """One open Session call: the queue its requests are taken from, and its answers."""

    def __init__(self, connection: Connection):
        self.requests: queue.SimpleQueue = queue.SimpleQueue()
        # The request iterator gRPC's sending thread pulls from; None ends it (a half-close).
        self.responses = connection.stub().Session(iter(self.requests.get, None),
                                                   metadata=connection.metadata)
        self.timeout = connection.timeout
        # When the answer in flight is due (time.monotonic()), or None with none in flight.
        self.due: float | None = None
        self.timed_out = False

    def cancel(self) -> None:
        self.requests.put(None)
        self.responses.cancel()


class _Watchdog:
    """The process's thread that cancels streams whose answer is overdue."""

    def __init__(self) -> None:
        self.pid = os.getpid()
        self.streams: weakref.WeakSet[_Stream] = weakref.WeakSet()
        self.lock = threading.Lock()
        thread = threading.Thread(target=self._run, name="gymrpc-stream-deadlines", daemon=True)
        thread.start()

    def _run(self) -> None:
        while True:
            with self.lock:
                streams = list(self.streams)
            # A quarter of the shortest timeout: an overdue answer fails at most 25% late.
            period = min((stream.timeout for stream in streams), default=1.0) / 4
            time.sleep(min(max(period, 0.01), 1.0))
            now = time.monotonic()
            for stream in streams:
                due = stream.due
                if due is not None and now > due:
                    stream.timed_out = True
                    stream.cancel()


_watchdog: _Watchdog | None = None
_watchdog_lock = threading.Lock()


def _watch(stream: _Stream) -> None:
    global _watchdog
    with _watchdog_lock:
        if _watchdog is None or _watchdog.pid != os.getpid():
            _watchdog = _Watchdog()  # the parent's thread does not survive a fork
        watchdog = _watchdog
    with watchdog.lock:
        watchdog.streams.add(stream)


class StreamTransport:
    """Requests on a Session stream, opened at the first request of each process and again
    after a stream broke (a server restart: the error is raised, and the next request, after
    reconnect(), opens a new one)."""

    def __init__(self, connection: Connection):
        self._connection = connection
        self._stream: _Stream | None = None
        self._pid: int | None = None
        self._step = env_service_pb2.SessionRequest()
        self.step_request = self._step.step

    def call(self, kind: str, request: Any, description: str) -> Any:
        return self._send(env_service_pb2.SessionRequest(**{kind: request}), description)

    def step(self, description: str) -> env_service_pb2.StepResponse:
        """Sends step_request as it stands."""
        return self._send(self._step, description)

    def _send(self, request: env_service_pb2.SessionRequest, description: str) -> Any:
        connection = self._connection
        if connection.closed:
            raise connection.error(grpc.StatusCode.FAILED_PRECONDITION,
                                   "this client closed the connection", description)
        stream = self._stream
        if stream is None or self._pid != os.getpid():
            stream = self._open()
        stream.requests.put(request)
        stream.due = time.monotonic() + stream.timeout
        try:
            response = next(stream.responses)
        except grpc.RpcError as error:
            self._stream = None
            stream.cancel()  # ends the request iterator, which gRPC's sending thread waits on
            if stream.timed_out:
                raise connection.error(grpc.StatusCode.DEADLINE_EXCEEDED,
                                       "no answer on the Session stream in time",
                                       description) from None
            raise errors.from_rpc_error(error, description, connection.target,
                                        connection.timeout) from None
        except StopIteration:
            self._stream = None
            stream.cancel()
            raise connection.error(grpc.StatusCode.UNAVAILABLE,
                                   "the server ended the Session stream", description) from None
        finally:
            stream.due = None
        answer = response.WhichOneof("response")
        if answer == "error":
            raise connection.error(errors.code_from_number(response.error.code),
                                   response.error.message, description)
        return getattr(response, answer)

    def _open(self) -> _Stream:
        stream = _Stream(self._connection)
        _watch(stream)
        self._stream = stream
        self._pid = os.getpid()
        return stream

    def close(self) -> None:
        """Ends this process's stream, if one is open; the next request would open another."""
        stream, self._stream = self._stream, None
        if stream is not None and self._pid == os.getpid():
            stream.cancel()


def make_transport(connection: Connection, streaming: bool) -> UnaryTransport | StreamTransport:
    return StreamTransport(connection) if streaming else UnaryTransport(connection)
