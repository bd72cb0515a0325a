"""RemoteEnv: an environment that lives in a gymrpc-server, with Gymnasium's exact API.

    env = gymrpc.make("Taxi-v3", target="127.0.0.1:50051", render_mode="ansi")
    observation, info = env.reset(seed=42)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
    print(env.render())
    env.close()

It is a gymnasium.Env whenever gymnasium is importable (see compat.py), so Gymnasium's
wrappers, Stable-Baselines3 and CleanRL take it as they take a local environment. Every call is
one unary RPC with a deadline; a failed call raises gymrpc.Error with the server's status code
and message, and changes nothing on the server. After the server went away (a restart),
reconnect() makes the environment again.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import grpc
import numpy as np

from gymrpc import compat, errors, reconnect, space_proto, structs, tensors
from gymrpc.connection import DEFAULT_TARGET, Connection
from gymrpc.spec import EnvSpec
from gymrpc.v1 import env_service_pb2


def connect(target: str | Connection, connection_options: Mapping[str, Any]) -> tuple[
        Connection, bool]:
    """Returns the Connection to use and whether the caller owns it (and closes it).

    `target` is a host:port, for which a Connection is made with `connection_options` (token,
    certificates, timeout), or a Connection to share, which then takes no options.
    """
    if isinstance(target, Connection):
        given = sorted(name for name, value in connection_options.items() if value is not None)
        if given:
            raise ValueError(f"{', '.join(given)} belong to the Connection; pass them to "
                             "Connection(...) or pass a host:port as target")
        return target, False
    options = {name: value for name, value in connection_options.items() if value is not None}
    return Connection(target, **options), True


def check_seed(seed: Any) -> int | None:
    """A reset seed as the wire takes it: None, or an int in [0, 2**64)."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"a seed is an int or None, not {type(seed).__name__}")
    if not 0 <= int(seed) < 2**64:
        raise ValueError(f"a seed is in [0, 2**64), not {seed}")
    return int(seed)


def make_kwargs(env_kwargs: Mapping[str, Any] | None, kwargs: Mapping[str, Any]) -> dict:
    """The environment's kwargs: `env_kwargs` (for names make itself takes, such as
    PendulumCart-v0's `target`) together with the other keyword arguments."""
    merged = dict(env_kwargs or {})
    repeated = sorted(set(merged) & set(kwargs))
    if repeated:
        raise ValueError(f"{', '.join(repeated)} given both in env_kwargs and as keywords")
    merged.update(kwargs)
    return merged


class RemoteEnv(compat.Env):
    """An environment made on a gymrpc-server (gymnasium.make(env_id, ...) over the wire).

    Args:
        env_id: the environment, e.g. "Taxi-v3"; an unknown id raises NotFoundError, whose
            message lists the registered versions.
        target: the server's host:port, or a Connection to share with other environments.
        render_mode: one of the spec's render modes ("ansi", "rgb_array"), or None.
        max_episode_steps: overrides the spec's time limit (truncation) when given.
        env_kwargs: kwargs of the environment, for names that clash with this signature's.
        token, root_certificates, certificate_chain, private_key, tls, timeout: as for
            Connection; only with a host:port target.
        **kwargs: the environment's kwargs (ListEnvs / `spec.accepted_kwargs` lists them).
    """

    def __init__(self, env_id: str, target: str | Connection = DEFAULT_TARGET, *,
                 render_mode: str | None = None, max_episode_steps: int | None = None,
                 env_kwargs: Mapping[str, Any] | None = None, token: str | None = None,
                 root_certificates: bytes | str | None = None,
                 certificate_chain: bytes | str | None = None,
                 private_key: bytes | str | None = None, tls: bool | None = None,
                 timeout: float | None = None, **kwargs: Any):
        kwargs = make_kwargs(env_kwargs, kwargs)
        self._closed = True  # until the environment exists, so close() has nothing to do
        self._connection, self._owns_connection = connect(target, {
            "token": token, "root_certificates": root_certificates,
            "certificate_chain": certificate_chain, "private_key": private_key, "tls": tls,
            "timeout": timeout})
        try:
            request = env_service_pb2.MakeRequest(env_id=env_id, render_mode=render_mode or "",
                                                  kwargs=structs.to_struct(kwargs))
            if max_episode_steps is not None:
                request.max_episode_steps = max_episode_steps
            self._make_request = request  # what reconnect() sends again
            made = self._connection.call("Make", request, f"Make({env_id!r})")
        except BaseException:
            self._close_connection()
            raise
        self._handle = made.handle
        self._closed = False
        self._transition_model: dict[int, dict[int, list[tuple]]] | None = None
        try:
            self.spec = EnvSpec.from_proto(made.spec, kwargs)
            self.observation_space = space_proto.space_from_proto(made.spec.observation_space,
                                                                  compat.spaces)
            self.action_space = space_proto.space_from_proto(made.spec.action_space,
                                                             compat.spaces)
        except BaseException:
            self.close()
            raise
        self.render_mode = render_mode
        self.metadata = {"render_modes": list(made.spec.render_modes)}

    # Gymnasium's API.

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Starts an episode: the same seed gives the same episode, bit for bit.

        Without a seed, the environment's generator goes on (seeded from entropy until the
        first seed). `options` are the environment's reset options.
        """
        seed = check_seed(seed)
        # gymnasium.Env.reset seeds self.np_random; the environment's own generator is the
        # server's.
        super().reset(seed=seed)
        request = env_service_pb2.ResetRequest(handle=self._handle,
                                               options=structs.to_struct(options, "options"))
        if seed is not None:
            request.seed = seed
        response = self._call("Reset", request)
        return (space_proto.observation_from_tensor(response.observation),
                structs.info_from_struct(response.info))

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Takes `action`: (observation, reward, terminated, truncated, info).

        An action outside the action space raises InvalidArgumentError and changes nothing;
        stepping an ended episode raises FailedPreconditionError until reset.
        """
        request = env_service_pb2.StepRequest(
            handle=self._handle,
            action=space_proto.element_to_tensor(self.action_space, action, compat.spaces))
        response = self._call("Step", request)
        return (space_proto.observation_from_tensor(response.observation), response.reward,
                response.terminated, response.truncated,
                structs.info_from_struct(response.info))

    def render(self) -> np.ndarray | str | None:
        """The current frame: a uint8 (height, width, 3) array for "rgb_array", the text for
        "ansi", None for an environment made without a render mode."""
        if self.render_mode is None:
            return None
        response = self._call("Render", env_service_pb2.RenderRequest(handle=self._handle))
        if response.WhichOneof("frame") == "rgb_array":
            return tensors.to_numpy(response.rgb_array)
        return response.ansi

    def close(self) -> None:
        """Closes the environment on the server; calling it again does nothing.

        An environment the server no longer has (closed for being idle, or a restarted or
        vanished server) counts as closed.
        """
        if self._closed:
            return
        self._closed = True
        try:
            self._connection.call("Close", env_service_pb2.CloseRequest(handle=self._handle),
                                  f"Close on {self.spec.id if self.spec else 'the environment'}")
        except (errors.NotFoundError, errors.UnavailableError):
            # Nothing left to close: a restarted server forgot the environment, and a vanished
            # one's idle timeout reaps it.
            pass
        finally:
            self._close_connection()

    def __enter__(self) -> RemoteEnv:
        return self

    def __exit__(self, *exc_info: Any) -> bool:
        self.close()
        return False

    @property
    def P(self) -> dict[int, dict[int, list[tuple[float, int, float, bool]]]]:
        """Gymnasium's env.unwrapped.P: P[state][action] is the list of (probability,
        next_state, reward, terminated), fetched once, for environments whose spec has
        has_transition_model (FailedPreconditionError for the others)."""
        if self._transition_model is None:
            response = self._call("GetTransitionModel",
                                  env_service_pb2.GetTransitionModelRequest(handle=self._handle))
            model: dict[int, dict[int, list[tuple]]] = {
                state: {action: [] for action in range(response.num_actions)}
                for state in range(response.num_states)}
            for t in response.transitions:
                model[t.state][t.action].append(
                    (t.probability, t.next_state, t.reward, t.terminated))
            self._transition_model = model
        return self._transition_model

    # gymrpc's own.

    def reconnect(self, timeout: float = reconnect.DEFAULT_RECONNECT_SECONDS) -> None:
        """Makes the environment again after its server went away.

        A server that is gone answers every call with UnavailableError at once. This waits
        for it, with backoff, for up to `timeout` seconds, and makes the environment again with
        the same id, kwargs, render mode and time limit. The episode in flight is lost: call
        reset() next, as after make. Raises DeadlineExceededError when the server does not
        answer in time, and the server's error when it refuses the environment.
        """
        if self._closed:
            raise errors.make_error(grpc.StatusCode.FAILED_PRECONDITION,
                                    "this client closed the environment; make a new one",
                                    f"reconnect of {self.spec.id}", self._connection.target,
                                    self._connection.timeout)
        made = reconnect.remake(self._connection, self._handle, self._make_request,
                                f"Make({self.spec.id!r}) again", timeout)
        self._handle = made.handle
        self._transition_model = None

    @property
    def handle(self) -> str:
        """The server's opaque handle of this environment."""
        return self._handle

    @property
    def connection(self) -> Connection:
        """The connection the calls go through."""
        return self._connection

    @property
    def closed(self) -> bool:
        return self._closed

    def _call(self, method: str, request: Any) -> Any:
        if self._closed:
            raise errors.make_error(grpc.StatusCode.FAILED_PRECONDITION,
                                    "this client closed the environment; make a new one",
                                    f"{method} on {self.spec.id}", self._connection.target,
                                    self._connection.timeout)
        return self._connection.call(method, request, f"{method} on {self.spec.id}")

    def _close_connection(self) -> None:
        if self._owns_connection:
            self._connection.close()


def make(env_id: str, target: str | Connection = DEFAULT_TARGET, **kwargs: Any) -> RemoteEnv:
    """gymnasium.make over the wire: RemoteEnv(env_id, target, **kwargs).

    `kwargs` are RemoteEnv's: render_mode, max_episode_steps, env_kwargs, the connection's
    options (token, certificates, tls, timeout) and the environment's kwargs.
    """
    return RemoteEnv(env_id, target, **kwargs)
