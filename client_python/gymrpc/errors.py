"""The exceptions of the Python client: a gRPC status as a Python exception.

A failed call raises `Error` (or the subclass for its status code), which keeps the code and the
server's message, so code can branch on `error.code` as a C++ caller branches on a Status, and
a person reading the traceback sees what was called, on which server, and what to do next. An
Error pickles with its code, details and message, so one raised in a worker process (an
AsyncVectorEnv's, a SubprocVecEnv's) reaches the parent as the same exception.
"""

from __future__ import annotations

from typing import Any

import grpc


class Error(Exception):
    """A call to a gymrpc-server failed.

    Attributes:
        code: the gRPC status code (`grpc.StatusCode.NOT_FOUND`, ...).
        details: the server's message, unchanged (for a refused call it names the problem and
            what is allowed).

    Made from a code and details, or from another Error (a copy: how Gymnasium's
    AsyncVectorEnv re-raises a worker's exception, `type(error)(error)`), or from a message
    alone (the class's own code, UNKNOWN for Error itself).
    """

    default_code = grpc.StatusCode.UNKNOWN

    def __init__(self, code: Any, details: str | None = None, message: str | None = None):
        if isinstance(code, Error):
            code, details, message = code.code, code.details, str(code)
        elif not isinstance(code, grpc.StatusCode):
            code, details = self.default_code, str(code) if details is None else details
        super().__init__(message if message is not None else f"{code.name}: {details}")
        self.code = code
        self.details = details or ""

    def __reduce__(self) -> tuple:
        # Exception's own reduction passes only self.args (the message) to __init__.
        return (type(self), (self.code, self.details, str(self)))


class NotFoundError(Error):
    """NOT_FOUND: an unknown environment id, or an unknown, closed or reaped handle."""

    default_code = grpc.StatusCode.NOT_FOUND


class InvalidArgumentError(Error):
    """INVALID_ARGUMENT: bad kwargs or options, or an action outside the action space."""

    default_code = grpc.StatusCode.INVALID_ARGUMENT


class FailedPreconditionError(Error):
    """FAILED_PRECONDITION: a call out of order (step before reset, after the episode ended)."""

    default_code = grpc.StatusCode.FAILED_PRECONDITION


class ResourceExhaustedError(Error):
    """RESOURCE_EXHAUSTED: a server limit (environments, copies, streams, message size)."""

    default_code = grpc.StatusCode.RESOURCE_EXHAUSTED


class UnavailableError(Error):
    """UNAVAILABLE: the server cannot be reached, or is shutting down."""

    default_code = grpc.StatusCode.UNAVAILABLE


class DeadlineExceededError(Error):
    """DEADLINE_EXCEEDED: no answer within the call's timeout."""

    default_code = grpc.StatusCode.DEADLINE_EXCEEDED


class UnauthenticatedError(Error):
    """UNAUTHENTICATED: the server wants a token and the call carried none of its tokens."""

    default_code = grpc.StatusCode.UNAUTHENTICATED


class PermissionDeniedError(Error):
    """PERMISSION_DENIED: the environment was made with another token or certificate."""

    default_code = grpc.StatusCode.PERMISSION_DENIED


_CLASSES = {
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
    grpc.StatusCode.UNAUTHENTICATED: UnauthenticatedError,
    grpc.StatusCode.PERMISSION_DENIED: PermissionDeniedError,
}


def _hint(code: grpc.StatusCode, target: str, timeout: float) -> str:
    """What the caller can do about `code`, for the codes whose cause is on the client's side.

    The server's own messages already say what was wrong with a request; these codes come from
    the connection, where only the client knows its settings.
    """
    if code == grpc.StatusCode.UNAVAILABLE:
        return (f" (is a gymrpc-server listening on {target}, with the TLS settings this client "
                "uses? scripts/run starts one)")
    if code == grpc.StatusCode.DEADLINE_EXCEEDED:
        return f" (no answer within {timeout:g} s; pass a larger timeout= for slow calls)"
    if code == grpc.StatusCode.UNAUTHENTICATED:
        return " (pass token=, one of the tokens of the server's --auth_token_file)"
    return ""


def make_error(code: grpc.StatusCode, details: str, call: str, target: str,
               timeout: float) -> Error:
    """Returns the exception for `call` (e.g. "Step on Taxi-v3") failing with code and details."""
    message = f"{call} at {target} failed: {code.name}: {details}{_hint(code, target, timeout)}"
    return _CLASSES.get(code, Error)(code, details, message)


_CODES = {code.value[0]: code for code in grpc.StatusCode}


def code_from_number(number: int) -> grpc.StatusCode:
    """The grpc.StatusCode of a status code's number (google.rpc.Code), UNKNOWN if none."""
    return _CODES.get(number, grpc.StatusCode.UNKNOWN)


def from_rpc_error(error: grpc.RpcError, call: str, target: str, timeout: float) -> Error:
    """Returns the exception for a grpc.RpcError that `call` raised."""
    return make_error(error.code(), error.details() or "", call, target, timeout)
