"""RemoteEnv: an environment that lives in a gymrpc-server, with Gymnasium's exact API.

    env = gymrpc.make("Taxi-v3", target="127.0.0.1:50051", render_mode="ansi")
    observation, info = env.reset(seed=42)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())
    print(env.render())
    env.close()

It is a gymnasium.Env whenever gymnasium is importable (see compat.py), so Gymnasium's
wrappers, Stable-Baselines3 and CleanRL take it as they take a local environment, and its
`spec` is then a gymnasium EnvSpec that gymnasium.make remakes it from. Reset, step and render
travel on a Session stream (transport.py; streaming=False for unary calls), every request with a
deadline; a failed call raises gymrpc.Error with the server's status code and message, and
changes nothing on the server. After the server went away (a restart), reconnect() makes the
environment again.

The environment is closed on the server by close(), and also when the object is garbage
collected or the interpreter exits without close(), and by the server itself when this
process's connection ends (its lease, connection.py), so that a script that raises, is
interrupted or killed leaves nothing behind.
"""

from __future__ import annotations

import os
import weakref
from collections.abc import Mapping
from typing import Any

import grpc
import numpy as np

from gymrpc import compat, errors, reconnect, space_proto, structs, tensors
from gymrpc.connection import DEFAULT_TARGET, Connection
from gymrpc.spec import EnvSpec, gymnasium_spec
from gymrpc.transport import make_transport
from gymrpc.v1 import env_service_pb2

# The wire's max_episode_steps (an int32) at its largest: no time limit in practice, for
# max_episode_steps=-1, when the caller's own TimeLimit is to truncate.
NO_TIME_LIMIT = 2**31 - 1

# How long a close at garbage collection or exit waits for the server: it must not hold up an
# exit when the server is gone (the lease and the idle timeout still free the environment).
_RELEASE_TIMEOUT_SECONDS = 1.0

# The RPC each kind of request stands for, as errors name the call.
_CALL_NAMES = {"reset": "Reset", "step": "Step", "render": "Render"}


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
        raise ValueError(f"a seed is in [0, 2**64), the wire's uint64 (ResetRequest.seed), "
                         f"not {seed}")
    return int(seed)


def entropy_seed() -> int:
    """A seed from the operating system's entropy, within the wire's 64 bits."""
    return int(np.random.SeedSequence().generate_state(1, np.uint64)[0])


def wire_time_limit(max_episode_steps: int | None) -> int | None:
    """MakeRequest.max_episode_steps for the argument: -1 is no limit (Gymnasium's -1)."""
    if max_episode_steps is None:
        return None
    if isinstance(max_episode_steps, bool) or not isinstance(max_episode_steps,
                                                             (int, np.integer)):
        raise TypeError(f"max_episode_steps is an int, not {type(max_episode_steps).__name__}")
    if max_episode_steps == -1:
        return NO_TIME_LIMIT
    if not 0 < max_episode_steps <= NO_TIME_LIMIT:
        raise ValueError(f"max_episode_steps is a number of steps >= 1, or -1 for none, not "
                         f"{max_episode_steps}")
    return int(max_episode_steps)


def make_kwargs(env_kwargs: Mapping[str, Any] | None, kwargs: Mapping[str, Any]) -> dict:
    """The environment's kwargs: `env_kwargs` (for names make itself takes, such as
    PendulumCart-v0's `target`) together with the other keyword arguments."""
    merged = dict(env_kwargs or {})
    repeated = sorted(set(merged) & set(kwargs))
    if repeated:
        raise ValueError(f"{', '.join(repeated)} given both in env_kwargs and as keywords")
    merged.update(kwargs)
    return merged


class Release:
    """What closing an environment needs, apart from the environment: a finalizer holds it, so
    it must not hold the environment itself (which could then never be collected)."""

    def __init__(self, connection: Connection, owns_connection: bool, name: str):
        self.connection = connection
        self.owns_connection = owns_connection
        self.name = name
        self.handle = ""
        self.transport: Any = None
        self.pid = os.getpid()
        self.done = False

    def __call__(self, quietly: bool = True) -> None:
        """Closes the environment (its stream, then the handle, then an owned connection),
        once.

        `quietly` (garbage collection, exit): with a short deadline, and no error raised. A
        process forked after the environment was made leaves it alone: it is its parent's.
        """
        if self.done or os.getpid() != self.pid:
            return
        self.done = True
        try:
            if self.transport is not None:
                self.transport.close()
            if self.handle:
                try:
                    self.connection.call("Close",
                                         env_service_pb2.CloseRequest(handle=self.handle),
                                         f"Close on {self.name}",
                                         timeout=_RELEASE_TIMEOUT_SECONDS if quietly else None)
                except (errors.NotFoundError, errors.UnavailableError):
                    # Nothing left to close: a restarted server forgot the environment, and a
                    # vanished one's lease and idle timeout reap it.
                    pass
                except errors.Error:
                    if not quietly:
                        raise
        finally:
            if self.owns_connection:
                self.connection.close()


class RemoteEnv(compat.Env):
    """An environment made on a gymrpc-server (gymnasium.make(env_id, ...) over the wire).

    Args:
        env_id: the environment, e.g. "Taxi-v3"; an unknown id raises NotFoundError, whose
            message lists the registered versions.
        target: the server's host:port, or a Connection to share with other environments.
        render_mode: one of the spec's render modes ("ansi", "rgb_array"), or None.
        max_episode_steps: overrides the spec's time limit (truncation) when given; -1 lifts it
            (for a TimeLimit of the caller's own, as gymnasium.make's with this id adds).
        env_kwargs: kwargs of the environment, for names that clash with this signature's.
        streaming: reset, step and render on a Session stream (fastest); False: unary calls.
        clip_actions: clip Box actions into the action space before they are sent, as
            Gymnasium's Pendulum does inside; by default the server refuses them with
            InvalidArgumentError.
        token, root_certificates, certificate_chain, private_key, tls, timeout, lease: as for
            Connection; only with a host:port target.
        **kwargs: the environment's kwargs (ListEnvs / `remote_spec.accepted_kwargs` lists them).
    """

    def __init__(self, env_id: str, target: str | Connection = DEFAULT_TARGET, *,
                 render_mode: str | None = None, max_episode_steps: int | None = None,
                 env_kwargs: Mapping[str, Any] | None = None, streaming: bool = True,
                 clip_actions: bool = False, token: str | None = None,
                 root_certificates: bytes | str | None = None,
                 certificate_chain: bytes | str | None = None,
                 private_key: bytes | str | None = None, tls: bool | None = None,
                 timeout: float | None = None, lease: bool | None = None, **kwargs: Any):
        kwargs = make_kwargs(env_kwargs, kwargs)
        self._closed = True  # until the environment exists, so close() has nothing to do
        self._connection, owns_connection = connect(target, {
            "token": token, "root_certificates": root_certificates,
            "certificate_chain": certificate_chain, "private_key": private_key, "tls": tls,
            "timeout": timeout, "lease": lease})
        self._release = Release(self._connection, owns_connection, env_id)
        self._finalizer = weakref.finalize(self, self._release)
        request = env_service_pb2.MakeRequest(env_id=env_id, render_mode=render_mode or "",
                                              kwargs=structs.to_struct(kwargs))
        limit = wire_time_limit(max_episode_steps)
        if limit is not None:
            request.max_episode_steps = limit
        self._make_request = request  # what reconnect() sends again
        try:
            made = self._connection.make(request, f"Make({env_id!r})")
        except BaseException:
            self._finalizer()  # closes an owned connection now, not at garbage collection
            raise
        self._handle = self._release.handle = made.handle
        self._closed = False
        self._transport = self._release.transport = make_transport(self._connection, streaming)
        self._transport.step_request.handle = made.handle
        self._transition_model: dict[int, dict[int, list[tuple]]] | None = None
        self._streaming = streaming
        self._seeded = False
        try:
            self.remote_spec = EnvSpec.from_proto(made.spec, kwargs)
            self.observation_space = space_proto.space_from_proto(made.spec.observation_space,
                                                                  compat.spaces)
            self.action_space = space_proto.space_from_proto(made.spec.action_space,
                                                             compat.spaces)
            self._observation_from_tensor = space_proto.observation_reader(
                self.observation_space, compat.spaces)
            self._write_action = space_proto.action_writer(self.action_space, compat.spaces,
                                                           clip_actions)
        except BaseException:
            self.close()
            raise
        self.render_mode = render_mode
        self.metadata = {"render_modes": list(made.spec.render_modes)}
        if made.spec.HasField("render_fps"):
            self.metadata["render_fps"] = made.spec.render_fps
        make_options = {name: value for name, value in (
            ("render_mode", render_mode), ("streaming", None if streaming else False),
            ("clip_actions", clip_actions or None)) if value is not None}
        self.spec = (gymnasium_spec(self.remote_spec, self._connection, make_options)
                     if compat.GYMNASIUM else self.remote_spec)
        self._name = self.remote_spec.id
        self._step_description = f"Step on {self._name}"

    # Gymnasium's API. step is the call that counts: it fills the transport's own request in
    # place (transport.py) and reads the answer with readers made once (space_proto.py).

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Starts an episode: the same seed gives the same episode, bit for bit.

        Without a seed, the environment's generator goes on; the first reset without one picks
        a seed from entropy. Either way the seed is also np_random's (Gymnasium's
        env.np_random, seeded as Gymnasium seeds it), so env.np_random_seed replays the
        episode. `options` are the environment's reset options.
        """
        seed = check_seed(seed)
        if seed is None and not self._seeded:
            seed = entropy_seed()
        self._seeded = True
        # Gymnasium's Env.reset seeds self.np_random; the environment's own generator, started
        # from the same seed, is the server's.
        super().reset(seed=seed)
        request = env_service_pb2.ResetRequest(handle=self._handle)
        if options:
            request.options.CopyFrom(structs.to_struct(options, "options"))
        if seed is not None:
            request.seed = seed
        response = self._call("reset", request)
        return (self._observation_from_tensor(response.observation),
                structs.info_from_struct(response.info))

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Takes `action`: (observation, reward, terminated, truncated, info).

        An action outside the action space raises InvalidArgumentError and changes nothing
        (unless made with clip_actions); stepping an ended episode raises
        FailedPreconditionError until reset.
        """
        if self._closed:
            raise self._closed_error("Step")
        transport = self._transport
        self._write_action(transport.step_request.action, action)
        response = transport.step(self._step_description)
        return (self._observation_from_tensor(response.observation), response.reward,
                response.terminated, response.truncated,
                structs.info_from_struct(response.info))

    def render(self) -> np.ndarray | str | None:
        """The current frame: a uint8 (height, width, 3) array for "rgb_array", the text for
        "ansi", None for an environment made without a render mode."""
        if self.render_mode is None:
            return None
        response = self._call("render", env_service_pb2.RenderRequest(handle=self._handle))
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
        self._finalizer.detach()
        self._release(quietly=False)  # nothing, if exit or the collector released it already

    def __enter__(self) -> RemoteEnv:
        return self

    def __exit__(self, *exc_info: Any) -> bool:
        self.close()
        return False

    def __reduce_ex__(self, protocol: Any) -> Any:
        raise TypeError(
            f"a RemoteEnv ({self._name!r}) cannot be pickled or copied: it is a handle on an "
            f"environment that lives in the server at {self._connection.target}, whose episode "
            "cannot travel. Pass a function that makes one instead (lambda: "
            "gymrpc.make(...)), which is what AsyncVectorEnv and SubprocVecEnv take, or "
            "gymnasium.make(env.spec) for a new copy")

    @property
    def P(self) -> dict[int, dict[int, list[tuple[float, int, float, bool]]]]:
        """Gymnasium's env.unwrapped.P: P[state][action] is the list of (probability,
        next_state, reward, terminated), fetched once, for environments whose spec has
        has_transition_model (FailedPreconditionError for the others)."""
        if self._transition_model is None:
            response = self._unary("GetTransitionModel",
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
            raise self._connection.error(grpc.StatusCode.FAILED_PRECONDITION,
                                         "this client closed the environment; make a new one",
                                         f"reconnect of {self._name}")
        self._transport.close()
        made = reconnect.remake(self._connection, self._handle, self._make_request,
                                f"Make({self._name!r}) again", timeout)
        self._handle = self._release.handle = made.handle
        self._transport.step_request.handle = made.handle
        self._transition_model = None
        self._seeded = False

    @property
    def handle(self) -> str:
        """The server's opaque handle of this environment."""
        return self._handle

    @property
    def connection(self) -> Connection:
        """The connection the calls go through."""
        return self._connection

    @property
    def streaming(self) -> bool:
        """Whether reset, step and render travel on a Session stream."""
        return self._streaming

    @property
    def closed(self) -> bool:
        return self._closed

    def _call(self, kind: str, request: Any) -> Any:
        if self._closed:
            raise self._closed_error(_CALL_NAMES[kind])
        return self._transport.call(kind, request, f"{_CALL_NAMES[kind]} on {self._name}")

    def _unary(self, method: str, request: Any) -> Any:
        if self._closed:
            raise self._closed_error(method)
        return self._connection.call(method, request, f"{method} on {self._name}")

    def _closed_error(self, call: str) -> errors.Error:
        return self._connection.error(grpc.StatusCode.FAILED_PRECONDITION,
                                      "this client closed the environment; make a new one",
                                      f"{call} on {self._name}")


def make(env_id: str, target: str | Connection = DEFAULT_TARGET, **kwargs: Any) -> RemoteEnv:
    """gymnasium.make over the wire: RemoteEnv(env_id, target, **kwargs).

    `kwargs` are RemoteEnv's: render_mode, max_episode_steps, env_kwargs, streaming,
    clip_actions, the connection's options (token, certificates, tls, timeout, lease) and the
    environment's kwargs.
    """
    return RemoteEnv(env_id, target, **kwargs)
