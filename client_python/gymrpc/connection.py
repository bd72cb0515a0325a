"""Connection: one channel to a gymrpc-server, with its credentials and a deadline per call.

RemoteEnv and RemoteVectorEnv make their calls through a Connection, which is where the
client's side of the contract lives, once: every call gets the same timeout (so a stuck server
fails the call instead of hanging the trainer), carries the bearer token when there is one, and
turns a grpc.RpcError into a gymrpc.Error that names the call, the server and the fix. Many
environments may share one Connection (one channel, one TCP connection).
"""

from __future__ import annotations

from typing import Any

import grpc

from gymrpc import errors
from gymrpc.spec import EnvSpec
from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc

DEFAULT_TARGET = "127.0.0.1:50051"
DEFAULT_TIMEOUT_SECONDS = 10.0


def _pem(value: bytes | str | None, name: str) -> bytes | None:
    """PEM contents as bytes, as grpc wants them (a str is encoded)."""
    if value is None or isinstance(value, bytes):
        return value
    if isinstance(value, str):
        return value.encode()
    raise TypeError(f"{name} is the PEM text (bytes or str), not a {type(value).__name__}")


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
    """

    def __init__(self, target: str = DEFAULT_TARGET, *, token: str | None = None,
                 root_certificates: bytes | str | None = None,
                 certificate_chain: bytes | str | None = None,
                 private_key: bytes | str | None = None, tls: bool | None = None,
                 timeout: float = DEFAULT_TIMEOUT_SECONDS):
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
        self._metadata = (("authorization", f"Bearer {token.strip()}"),) if token else ()
        if tls:
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_pem(root_certificates, "root_certificates"),
                private_key=_pem(private_key, "private_key"),
                certificate_chain=_pem(certificate_chain, "certificate_chain"))
            self._channel = grpc.secure_channel(target, credentials)
        else:
            self._channel = grpc.insecure_channel(target)
        self._stub = env_service_pb2_grpc.EnvServiceStub(self._channel)
        self._closed = False

    def call(self, method: str, request: Any, description: str | None = None) -> Any:
        """Calls RPC `method` with `request`; `description` ("Step on Taxi-v3") names it in
        errors.

        Raises gymrpc.Error (the subclass for the status code) when the call fails.
        """
        description = description or method
        if self._closed:
            raise errors.make_error(grpc.StatusCode.FAILED_PRECONDITION,
                                    "this client closed the connection", description,
                                    self.target, self.timeout)
        try:
            return getattr(self._stub, method)(request, timeout=self.timeout,
                                               metadata=self._metadata)
        except grpc.RpcError as error:
            raise errors.from_rpc_error(error, description, self.target, self.timeout) from None

    def wait_for_ready(self, seconds: float) -> bool:
        """Waits up to `seconds` for the channel to connect (it tries at once); whether it did."""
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
        """Closes the channel; environments still open on it can no longer be reached."""
        if not self._closed:
            self._closed = True
            self._channel.close()

    def __enter__(self) -> Connection:
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        return (f"Connection({self.target!r}, tls={self.tls}, token={bool(self._metadata)}, "
                f"timeout={self.timeout:g})")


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
