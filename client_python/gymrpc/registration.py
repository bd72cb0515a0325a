"""gymrpc's environments in Gymnasium's registry: gymnasium.make, make_vec and check_env on them.

    import gymnasium as gym
    import gymrpc

    gymrpc.register("127.0.0.1:50051")              # every id the server offers
    env = gym.make("gymrpc/CartPole-v1")             # wrapped as gym.make("CartPole-v1") is
    envs = gym.make_vec("gymrpc/CartPole-v1", num_envs=8)   # one RemoteVectorEnv

register() lists the server's environments and registers each as NAMESPACE/ID, with the server's
time limit and reward threshold, the entry points below and, as kwargs, the target and
connection options. gymnasium.make then wraps the environment as it wraps its own (the
passive checker, OrderEnforcing, and a TimeLimit of the spec's max_episode_steps, which
gymnasium.make's max_episode_steps= replaces), so the entry point makes it on the server with no
time limit of its own: the TimeLimit is Gymnasium's, and extends as far as asked. make_vec's
default mode makes one RemoteVectorEnv, whose copies the server steps in one call and which
truncate on the server at the spec's limit; "sync" and "async" make single environments.
"""

from __future__ import annotations

from typing import Any

from gymrpc import compat
from gymrpc.connection import DEFAULT_TARGET, Connection, list_envs
from gymrpc.remote_env import RemoteEnv
from gymrpc.spec import (DEFAULT_NAMESPACE, ENTRY_POINT, VECTOR_ENTRY_POINT, EnvSpec,
                         gymnasium_kwargs)
from gymrpc.vector_env import RemoteVectorEnv

# The keyword arguments of RemoteEnv and RemoteVectorEnv that are not the environment's.
_MAKE_OPTIONS = ("render_mode", "max_episode_steps", "streaming", "clip_actions", "token",
                 "root_certificates", "certificate_chain", "private_key", "tls", "timeout",
                 "lease", "autoreset_mode")


def _split(env_kwargs: dict[str, Any] | None, kwargs: dict[str, Any]) -> tuple[dict, dict]:
    """(make's options, the environment's kwargs): those named in gymnasium.make(..., k=v)
    override those the spec holds in env_kwargs, as gymnasium.make's override its spec's."""
    options = {name: kwargs.pop(name) for name in _MAKE_OPTIONS if name in kwargs}
    return options, {**(env_kwargs or {}), **kwargs}


def make_registered(env_id: str, target: str = DEFAULT_TARGET,
                    env_kwargs: dict[str, Any] | None = None, **kwargs: Any) -> RemoteEnv:
    """The entry point of gymrpc's ids: RemoteEnv(env_id, target, ...) with no time limit on the
    server, unless max_episode_steps is given (gymnasium.make adds its TimeLimit instead)."""
    options, env_kwargs = _split(env_kwargs, kwargs)
    options.setdefault("max_episode_steps", -1)
    return RemoteEnv(env_id, target, env_kwargs=env_kwargs, **options)


def make_registered_vector(env_id: str, num_envs: int = 1, target: str = DEFAULT_TARGET,
                           env_kwargs: dict[str, Any] | None = None,
                           **kwargs: Any) -> RemoteVectorEnv:
    """The vector entry point of gymrpc's ids: RemoteVectorEnv(env_id, num_envs, target, ...),
    its copies truncated on the server at the max_episode_steps that make_vec passes."""
    options, env_kwargs = _split(env_kwargs, kwargs)
    vector_env = RemoteVectorEnv(env_id, num_envs, target, env_kwargs=env_kwargs, **options)
    return vector_env


def register(target: str | Connection = DEFAULT_TARGET, namespace: str = DEFAULT_NAMESPACE,
             **options: Any) -> list[str]:
    """Registers every environment the server at `target` offers as `namespace`/ID with
    Gymnasium, and returns the ids registered (e.g. ["gymrpc/CartPole-v1", ...]).

    `options` are Connection's (token, certificates, tls, timeout, lease) and RemoteEnv's
    (streaming, clip_actions), stored in each spec's kwargs; a Connection as target gives its
    target and options. Registering again replaces the ids.
    """
    if not compat.GYMNASIUM:
        raise ImportError("gymrpc.register registers with Gymnasium, which is not installed; "
                          "use gymrpc.make and gymrpc.make_vec without it")
    import gymnasium

    if isinstance(target, Connection):
        connection_options = dict(target.options)
        specs = target.list_envs()
        target = target.target
    else:
        connection_options = {name: value for name, value in options.items()
                              if name not in ("streaming", "clip_actions")}
        specs = list_envs(target, **connection_options)
    make_options = {name: options[name] for name in ("streaming", "clip_actions")
                    if name in options}
    registered = []
    for remote in specs:
        remote_id = f"{namespace}/{remote.id}" if namespace else remote.id
        if remote_id in gymnasium.registry:
            del gymnasium.registry[remote_id]
        gymnasium.register(
            id=remote_id, entry_point=ENTRY_POINT, vector_entry_point=VECTOR_ENTRY_POINT,
            reward_threshold=remote.reward_threshold, nondeterministic=False,
            max_episode_steps=remote.max_episode_steps,
            kwargs=gymnasium_kwargs(EnvSpec(id=remote.id), target, connection_options,
                                    make_options))
        registered.append(remote_id)
    return registered
