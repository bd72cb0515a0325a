"""EnvSpec: what the server says an environment is, shaped like gymnasium's EnvSpec.

The fields Gymnasium's EnvSpec has (id, reward_threshold, max_episode_steps, kwargs, ...) keep
their names and meaning, so code and wrappers that read `env.spec` work unchanged; the server's
extra facts (description, render modes, the kwargs it accepts, whether it publishes a transition
model) follow them. Not frozen, because Gymnasium's wrappers copy a spec and add to
`additional_wrappers`. An environment's `remote_spec` is always one of these; its `spec` is one
too without gymnasium, and with gymnasium the real gymnasium EnvSpec that gymnasium_spec makes,
from which gymnasium.make (and check_env, through spec.make) makes the environment again.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from gymrpc import structs
from gymrpc.v1 import env_service_pb2


@dataclasses.dataclass
class KwargSpec:
    """One keyword argument the environment accepts at make time, or one option its reset
    accepts."""

    name: str
    # "bool", "int", "double", "string", "double_list" or "string_list".
    type: str
    default: Any
    description: str
    # For strings, the allowed values; empty means any string.
    choices: tuple[str, ...] = ()
    # For numbers, the inclusive bounds of each value, when bounded.
    min: float | None = None
    max: float | None = None
    # For lists, the most values; for strings (and each string of a list), the most UTF-8
    # bytes. The server refuses longer ones.
    max_items: int | None = None
    max_string_bytes: int | None = None

    @classmethod
    def from_proto(cls, message: env_service_pb2.KwargSpec) -> KwargSpec:
        type_name = env_service_pb2.KwargType.Name(message.type)
        return cls(name=message.name, type=type_name.removeprefix("KWARG_TYPE_").lower(),
                   default=structs.from_value(message.default_value),
                   description=message.description, choices=tuple(message.choices),
                   min=message.min if message.HasField("min") else None,
                   max=message.max if message.HasField("max") else None,
                   max_items=message.max_items if message.HasField("max_items") else None,
                   max_string_bytes=(message.max_string_bytes
                                     if message.HasField("max_string_bytes") else None))


@dataclasses.dataclass
class EnvSpec:
    """An environment's spec as made (its spaces are the environment's own attributes)."""

    id: str
    entry_point: str | None = None
    reward_threshold: float | None = None
    nondeterministic: bool = False
    # The time limit in steps (the override given at make time, if any); None: no limit.
    max_episode_steps: int | None = None
    order_enforce: bool = True
    disable_env_checker: bool = True
    # The kwargs the environment was made with (the defaults fill in the rest).
    kwargs: dict[str, Any] = dataclasses.field(default_factory=dict)
    additional_wrappers: tuple[Any, ...] = ()
    vector_entry_point: str | None = None
    # gymrpc's own: a paragraph on the environment, the render modes make accepts, every kwarg
    # accepted with its type, default and meaning, whether `env.P` answers, and every option
    # reset accepts, described as kwargs are.
    description: str = ""
    render_modes: tuple[str, ...] = ()
    accepted_kwargs: tuple[KwargSpec, ...] = ()
    has_transition_model: bool = False
    accepted_reset_options: tuple[KwargSpec, ...] = ()

    @classmethod
    def from_proto(cls, message: env_service_pb2.EnvSpec,
                   kwargs: dict[str, Any] | None = None) -> EnvSpec:
        return cls(
            id=message.id,
            reward_threshold=(message.reward_threshold
                              if message.HasField("reward_threshold") else None),
            max_episode_steps=(message.max_episode_steps
                               if message.HasField("max_episode_steps") else None),
            kwargs=dict(kwargs or {}),
            description=message.description,
            render_modes=tuple(message.render_modes),
            accepted_kwargs=tuple(KwargSpec.from_proto(kwarg) for kwarg in message.kwargs),
            has_transition_model=message.has_transition_model,
            accepted_reset_options=tuple(KwargSpec.from_proto(option)
                                         for option in message.reset_options))


# Where gymnasium.make and gymnasium.make_vec find gymrpc's environments (registration.py).
ENTRY_POINT = "gymrpc.registration:make_registered"
VECTOR_ENTRY_POINT = "gymrpc.registration:make_registered_vector"
DEFAULT_NAMESPACE = "gymrpc"

# The largest time limit the wire holds: what max_episode_steps=-1 asks the server for.
_NO_TIME_LIMIT = 2**31 - 1


def gymnasium_kwargs(remote: EnvSpec, target: str, connection_options: Mapping[str, Any],
                     make_options: Mapping[str, Any]) -> dict[str, Any]:
    """The kwargs of the entry point that makes `remote` again: the server's id and address,
    the connection's and make's options, and the environment's kwargs (under env_kwargs, as
    some environments have kwargs named like make's own, PendulumCart-v0's `target`)."""
    kwargs = {"env_id": remote.id, "target": target, **connection_options, **make_options}
    if remote.kwargs:
        kwargs["env_kwargs"] = dict(remote.kwargs)
    return kwargs


def gymnasium_spec(remote: EnvSpec, connection: Any, make_options: Mapping[str, Any],
                   namespace: str = DEFAULT_NAMESPACE, extra_kwargs: Mapping[str, Any] = {}
                   ) -> Any:
    """The gymnasium.envs.registration.EnvSpec of an environment made as `remote` says, through
    `connection`, with `make_options` (render_mode, streaming, ...): gymnasium.make(spec) makes
    another such environment, wrapped as gymnasium.make wraps one (PassiveEnvChecker,
    OrderEnforcing, TimeLimit of the spec's max_episode_steps)."""
    from gymnasium.envs.registration import EnvSpec as GymnasiumEnvSpec

    limit = remote.max_episode_steps
    return GymnasiumEnvSpec(
        id=f"{namespace}/{remote.id}" if namespace else remote.id, entry_point=ENTRY_POINT,
        reward_threshold=remote.reward_threshold, nondeterministic=False,
        max_episode_steps=None if limit == _NO_TIME_LIMIT else limit,
        kwargs={**gymnasium_kwargs(remote, connection.target, connection.options, make_options),
                **extra_kwargs},
        vector_entry_point=VECTOR_ENTRY_POINT)
