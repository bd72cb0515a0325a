"""Connection: one channel to a gymrpc-server, with its credentials and a deadline per call.

RemoteEnv and RemoteVectorEnv make their calls through a Connection, which is where the
client's side of the contract lives, once: every call gets the same timeout (so a stuck server
fails the call instead of hanging the trainer), carries the bearer token when there is one, and
turns a grpc.RpcError into a gymrpc.Error that names the call, the server and the fix. Many
environments may share one Connection (one channel, one TCP connection).

Per process: the channel is made at the first call of each process, so that a Connection (or an
environment holding one) inherited through fork() never uses the parent's channel, whose socket
and gRPC state the child shares with the parent. (gRPC's own poller is the other half of fork
safety: see gymrpc/__init__.py.) A Connection also pickles as its settings, for spawned workers.

Leases (EnvService.Lease): each process's channel holds one lease, opened with its first Make;
the environments made through the Connection are bound to it, so the server closes them as soon
as this process's connection goes away, however the process ends (exit, crash, SIGKILL), rather
than after its idle timeout.
"""

from __future__ import annotations

import os
import threading
from typing import Any

import grpc

from gymrpc import errors
from gymrpc.spec import EnvSpec
from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc

DEFAULT_TARGET = "127.0.0.1:50051"
DEFAULT_TIMEOUT_SECONDS = 10.0

# Channels inherited from a parent process: never used nor closed in the child (their socket is
# the parent's too), only kept so that they are not destroyed either.
_INHERITED_CHANNELS: list[Any] = []

# A channel of its own connection: gRPC otherwise shares one TCP connection among the channels
# to a target, through a process-wide pool that a forked child inherits, so that the child's new
# channel would write into its parent's connection.
_CHANNEL_OPTIONS = (("grpc.use_local_subchannel_pool", 1),)


def _pem(value: bytes | str | None, name: str) -> bytes | None:
    """PEM contents as bytes, as grpc wants them (a str is encoded)."""
    if value is None or isinstance(value, bytes):
        return value
    if isinstance(value, str):
        return value.encode()
    raise TypeError(f"{name} is the PEM text (bytes or str), not a {type(value).__name__}")


class _Lease:
    """An open Lease call of one process and its id."""

    def __init__(self, call: Any, lease_id: str):
        self.call = call
        self.id = lease_id

    def ended(self) -> bool:
        return self.call.done()


class Connection:
    """A channel to `target` (host:port), plaintext or TLS, with an optional bearer token.

    Args:
        target: the server's host:port.
        token: sent as `authorization: Bearer <token>` with every call, for a server started
            with --auth_token_file (see read_token_file).
        root_certificates: PEM certificates of the CAs that signed the server's certificate,
            for a server started with --tls_cert_file; the channel then speaks TLS.
        certificate_chain, private_key: this client's PEM certificate and key, for a server
            started with --tls_client_ca_file (mutual TLS); both or neither, and only with TLS.
        tls: True speaks TLS trusting the system's CAs when root_certificates is not given;
            None (the default) speaks TLS exactly when root_certificates is given.
        timeout: the deadline of each call in seconds, from when it starts.
        lease: bind the environments made through this connection to its lease, so that the
            server closes them when this process's connection ends. False leaves them to Close
            and the server's idle timeout (for environments another process goes on using).
    """

    def __init__(self, target: str = DEFAULT_TARGET, *, token: str | None = None,
                 root_certificates: bytes | str | None = None,
                 certificate_chain: bytes | str | None = None,
                 private_key: bytes | str | None = None, tls: bool | None = None,
                 timeout: float = DEFAULT_TIMEOUT_SECONDS, lease: bool = True):
        if not isinstance(target, str) or not target:
            raise ValueError(f"target is the server's host:port, not {target!r}")
        if timeout is None or not timeout > 0:
            raise ValueError(f"timeout is a number of seconds > 0, not {timeout!r}")
        if (certificate_chain is None) != (private_key is None):
            raise ValueError("pass certificate_chain and private_key together (mutual TLS)")
        if tls is None:
            tls = root_certificates is not None
        if not tls and (root_certificates is not None or certificate_chain is not None):
            raise ValueError("certificates are for TLS: pass root_certificates (or tls=True), "
                             "and not tls=False")
        if token is not None and (not isinstance(token, str) or not token.strip()):
            raise ValueError("token is the text of one of the server's tokens")
        self.target = target
        self.timeout = float(timeout)
        self.tls = tls
        # The arguments again, as given: what pickling and an environment's spec carry.
        self.options: dict[str, Any] = {
            name: value for name, value in (
                ("token", token), ("root_certificates", root_certificates),
                ("certificate_chain", certificate_chain), ("private_key", private_key),
                ("tls", True if tls and root_certificates is None else None),
                ("timeout", self.timeout if self.timeout != DEFAULT_TIMEOUT_SECONDS else None),
                ("lease", None if lease else False)) if value is not None}
        self._credentials = (grpc.ssl_channel_credentials(
            root_certificates=_pem(root_certificates, "root_certificates"),
            private_key=_pem(private_key, "private_key"),
            certificate_chain=_pem(certificate_chain, "certificate_chain")) if tls else None)
        self._metadata = (("authorization", f"Bearer {token.strip()}"),) if token else ()
        self._use_lease = lease
        self._lock = threading.Lock()
        self._pid: int | None = None  # the process the channel below was made in
        self._channel: Any = None
        self._stub: Any = None
        self._lease: _Lease | None = None
        self._leases_unsupported = False
        self._closed = False

    @property
    def metadata(self) -> tuple[tuple[str, str], ...]:
        """The metadata every call carries (the bearer token, when there is one)."""
        return self._metadata

    @property
    def closed(self) -> bool:
        return self._closed

    def stub(self) -> env_service_pb2_grpc.EnvServiceStub:
        """This process's stub, on a channel made at its first use in the process."""
        if self._pid != os.getpid():
            self._open_channel()
        return self._stub

    def _open_channel(self) -> None:
        with self._lock:
            pid = os.getpid()
            if self._pid == pid:
                return
            if self._channel is not None:
                # Made before a fork, in the parent: its socket is the parent's too.
                _INHERITED_CHANNELS.append(self._channel)
            if self._credentials is not None:
                self._channel = grpc.secure_channel(self.target, self._credentials,
                                                    _CHANNEL_OPTIONS)
            else:
                self._channel = grpc.insecure_channel(self.target, _CHANNEL_OPTIONS)
            self._stub = env_service_pb2_grpc.EnvServiceStub(self._channel)
            self._lease = None
            self._pid = pid

    def error(self, code: grpc.StatusCode, details: str, description: str) -> errors.Error:
        """The exception for `description` (e.g. "Step on Taxi-v3") failing with code and
        details on this connection."""
        return errors.make_error(code, details, description, self.target, self.timeout)

    def call(self, method: str, request: Any, description: str | None = None,
             timeout: float | None = None) -> Any:
        """Calls RPC `method` with `request`; `description` ("Step on Taxi-v3") names it in
        errors; `timeout` replaces the connection's for this call.

        Raises gymrpc.Error (the subclass for the status code) when the call fails.
        """
        description = description or method
        if self._closed:
            raise self.error(grpc.StatusCode.FAILED_PRECONDITION,
                             "this client closed the connection", description)
        try:
            return getattr(self.stub(), method)(request, timeout=timeout or self.timeout,
                                                metadata=self._metadata)
        except grpc.RpcError as error:
            raise errors.from_rpc_error(error, description, self.target, self.timeout) from None

    def make(self, request: env_service_pb2.MakeRequest, description: str) -> Any:
        """Calls Make with `request`, bound to this process's lease (opened now if needed).

        A lease that ended since it was last looked at (a server restart) is replaced once.
        """
        request.lease_id = self.lease_id(description)
        try:
            return self.call("Make", request, description)
        except errors.NotFoundError as error:
            if not request.lease_id or "lease" not in error.details:
                raise
        self._lease = None
        request.lease_id = self.lease_id(description)
        return self.call("Make", request, description)

    def lease_id(self, description: str = "Lease") -> str:
        """This process's lease on the server, opened at its first use; "" without one (lease
        False, or a server that predates leases)."""
        if not self._use_lease or self._leases_unsupported:
            return ""
        stub = self.stub()
        lease = self._lease
        if lease is not None and not lease.ended():
            return lease.id
        call = stub.Lease(env_service_pb2.LeaseRequest(), metadata=self._metadata)
        # The call lives on without a deadline; only its answer must come in time.
        timer = threading.Timer(self.timeout, call.cancel)
        timer.daemon = True
        timer.start()
        try:
            answer = next(call)
        except grpc.RpcError as error:
            if error.code() == grpc.StatusCode.UNIMPLEMENTED:
                self._leases_unsupported = True
                return ""
            if error.code() == grpc.StatusCode.CANCELLED and not timer.is_alive():
                raise self.error(grpc.StatusCode.DEADLINE_EXCEEDED,
                                 "the server opened no lease in time", description) from None
            raise errors.from_rpc_error(error, f"Lease for {description}", self.target,
                                        self.timeout) from None
        finally:
            timer.cancel()
        self._lease = _Lease(call, answer.lease_id)
        return answer.lease_id

    def wait_for_ready(self, seconds: float) -> bool:
        """Waits up to `seconds` for the channel to connect (it tries at once); whether it did."""
        self.stub()
        try:
            grpc.channel_ready_future(self._channel).result(timeout=max(seconds, 0.0))
            return True
        except grpc.FutureTimeoutError:
            return False

    def list_envs(self) -> list[EnvSpec]:
        """The spec of every environment the server offers (with its default kwargs), by id."""
        response = self.call("ListEnvs", env_service_pb2.ListEnvsRequest())
        return [EnvSpec.from_proto(spec) for spec in response.envs]

    def close(self) -> None:
        """Closes the channel (and so this process's lease: the server closes the environments
        made with it); environments still open on it can no longer be reached."""
        if self._closed:
            return
        self._closed = True
        if self._pid == os.getpid():
            if self._lease is not None:
                self._lease.call.cancel()
            self._channel.close()

    def __enter__(self) -> Connection:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def __reduce__(self) -> tuple[Any, ...]:
        # Its settings travel, not its channel: the new process makes its own at first use.
        return (_connection_from_options, (self.target, self.options))

    def __repr__(self) -> str:
        return (f"Connection({self.target!r}, tls={self.tls}, token={bool(self._metadata)}, "
                f"timeout={self.timeout:g})")


def _connection_from_options(target: str, options: dict[str, Any]) -> Connection:
    return Connection(target, **options)


def read_token_file(path: str) -> str:
    """The first token of a file in the server's --auth_token_file format.

    One token a line; blank lines and lines starting with '#' are skipped.
    """
    with open(path, encoding="utf-8") as tokens:
        for line in tokens:
            token = line.strip()
            if token and not token.startswith("#"):
                return token
    raise ValueError(f"the token file {path} has no token")


def list_envs(target: str | Connection = DEFAULT_TARGET, **options: Any) -> list[EnvSpec]:
    """gymnasium.registry over the wire: the spec of every environment the server offers.

    `options` are Connection's (token, certificates, tls, timeout) for a host:port target.
    """
    if isinstance(target, Connection):
        return target.list_envs()
    with Connection(target, **options) as connection:
        return connection.list_envs()
