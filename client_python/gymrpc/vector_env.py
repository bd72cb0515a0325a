"""RemoteVectorEnv: num_envs copies of an environment on a gymrpc-server, with Gymnasium's
VectorEnv API (gymnasium.make_vec(env_id, num_envs, vectorization_mode="sync") over the wire).

    envs = gymrpc.make_vec("CartPole-v1", num_envs=8, target="127.0.0.1:50051")
    observations, infos = envs.reset(seed=0)        # copy i reset with seed 0 + i; (8, 4)
    observations, rewards, terminations, truncations, infos = envs.step(
        envs.action_space.sample())

The copies step together in one VectorStep call (on a Session stream, as RemoteEnv's steps),
in parallel on the server, and observations travel packed as one tensor. Infos are batched as
Gymnasium batches them (vector_info.py): the server packs each key of numbers or bools into one
tensor over the copies (MakeRequest's pack_infos), which becomes its array as it is, and sends
the rest per copy. The copies do not render. Closing, garbage collection, exit and leases work
as for RemoteEnv.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping, Sequence
from typing import Any

import grpc
import numpy as np

from gymrpc import base, compat, reconnect, space_proto, structs, tensors, vector_info
from gymrpc.connection import DEFAULT_TARGET, Connection
from gymrpc.remote_env import (Release, check_seed, connect, entropy_seed, make_kwargs,
                               wire_time_limit)
from gymrpc.spec import EnvSpec, gymnasium_spec
from gymrpc.transport import make_transport
from gymrpc.v1 import env_service_pb2

_CALL_NAMES = {"vector_reset": "VectorReset", "vector_step": "VectorStep"}

_WIRE_AUTORESET = {
    "NextStep": env_service_pb2.AUTORESET_MODE_NEXT_STEP,
    "SameStep": env_service_pb2.AUTORESET_MODE_SAME_STEP,
    "Disabled": env_service_pb2.AUTORESET_MODE_DISABLED,
}


def to_autoreset_mode(mode: Any) -> Any:
    """Returns `mode` as a member of compat.AutoresetMode (Gymnasium's when it has one).

    Takes a member of Gymnasium's or gymrpc's AutoresetMode, its value ("SameStep") or its
    name ("SAME_STEP", "same_step").
    """
    value = getattr(mode, "value", mode)
    for member in compat.AutoresetMode:
        if value == member.value or (isinstance(value, str)
                                     and value.upper() == member.name):
            return member
    raise ValueError(f"autoreset_mode is one of "
                     f"{', '.join(member.name for member in base.AutoresetMode)}, not {mode!r}")


class RemoteVectorEnv(compat.VectorEnv):
    """num_envs copies of `env_id` made on a gymrpc-server, reset and stepped together.

    Args:
        env_id: the environment, e.g. "CartPole-v1".
        num_envs: the number of copies (at most the server's --max_vector_copies).
        target: the server's host:port, or a Connection to share.
        max_episode_steps: overrides every copy's time limit when given (-1: none).
        autoreset_mode: what an ended copy does (AutoresetMode; NEXT_STEP by default).
        render_mode: None; the copies do not render (a server's vector environment has no
            frames), so any other value is refused: render single environments instead, e.g.
            gymnasium.make_vec(..., vectorization_mode="sync", render_mode="rgb_array").
        env_kwargs, streaming, token, root_certificates, certificate_chain, private_key, tls,
            timeout, lease, **kwargs: as for RemoteEnv.
    """

    def __init__(self, env_id: str, num_envs: int, target: str | Connection = DEFAULT_TARGET,
                 *, max_episode_steps: int | None = None,
                 autoreset_mode: Any = base.AutoresetMode.NEXT_STEP,
                 render_mode: str | None = None, env_kwargs: Mapping[str, Any] | None = None,
                 streaming: bool = True, token: str | None = None,
                 root_certificates: bytes | str | None = None,
                 certificate_chain: bytes | str | None = None,
                 private_key: bytes | str | None = None, tls: bool | None = None,
                 timeout: float | None = None, lease: bool | None = None, **kwargs: Any):
        self.closed = True  # until the copies exist (Gymnasium's VectorEnv.__del__ closes)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or (
                num_envs < 1):
            raise ValueError(f"num_envs is an int >= 1, not {num_envs!r}")
        if render_mode is not None:
            raise ValueError(
                f"a vector environment's copies do not render on the server, so render_mode "
                f"is None, not {render_mode!r}; for frames, make single environments, e.g. "
                "gymnasium.make_vec(..., vectorization_mode=\"sync\", "
                f"render_mode={render_mode!r})")
        kwargs = make_kwargs(env_kwargs, kwargs)
        mode = to_autoreset_mode(autoreset_mode)
        self._connection, owns_connection = connect(target, {
            "token": token, "root_certificates": root_certificates,
            "certificate_chain": certificate_chain, "private_key": private_key, "tls": tls,
            "timeout": timeout, "lease": lease})
        self._release = Release(self._connection, owns_connection, f"{env_id} x{num_envs}")
        self._finalizer = weakref.finalize(self, self._release)
        try:
            request = env_service_pb2.MakeRequest(env_id=env_id, num_envs=int(num_envs),
                                                  autoreset_mode=_WIRE_AUTORESET[mode.value],
                                                  kwargs=structs.to_struct(kwargs),
                                                  pack_infos=True)
            limit = wire_time_limit(max_episode_steps)
            if limit is not None:
                request.max_episode_steps = limit
            self._make_request = request  # what reconnect() sends again
            made = self._connection.make(request, f"Make({env_id!r}, num_envs={num_envs})")
        except BaseException:
            self._finalizer()
            raise
        self._handle = self._release.handle = made.handle
        self.closed = False
        self._transport = self._release.transport = make_transport(self._connection, streaming)
        self._seeded = False
        try:
            self.num_envs = made.num_envs
            self.remote_spec = EnvSpec.from_proto(made.spec, kwargs)
            self.single_observation_space = space_proto.space_from_proto(
                made.spec.observation_space, compat.spaces)
            self.single_action_space = space_proto.space_from_proto(made.spec.action_space,
                                                                    compat.spaces)
            self.observation_space = space_proto.batch_space(self.single_observation_space,
                                                             self.num_envs, compat.spaces)
            self.action_space = space_proto.batch_space(self.single_action_space,
                                                        self.num_envs, compat.spaces)
        except BaseException:
            self.close()
            raise
        self.autoreset_mode = mode
        self.metadata = {"autoreset_mode": mode, "render_modes": []}
        self.render_mode = None
        make_options = {name: value for name, value in (
            ("autoreset_mode", None if mode.name == "NEXT_STEP" else mode.name),
            ("streaming", None if streaming else False)) if value is not None}
        self.spec = (gymnasium_spec(self.remote_spec, self._connection, make_options,
                                    extra_kwargs={"num_envs": self.num_envs,
                                                  "vectorization_mode": "vector_entry_point"})
                     if compat.GYMNASIUM else self.remote_spec)

    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets every copy: with an int seed, copy i with seed + i; with a list, copy i with
        seed[i] (None: that copy's generator goes on), as Gymnasium's SyncVectorEnv does.

        options["reset_mask"] (num_envs bools) resets only those copies; the others keep their
        last observation. The other options go to every copy's reset. The first reset without
        a seed picks one from entropy, so envs.np_random_seed replays it.
        """
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is not None:
            mask = np.asarray(mask)
            if mask.dtype != np.bool_ or mask.shape != (self.num_envs,):
                raise ValueError(f"reset_mask is a bool array of shape ({self.num_envs},), "
                                 f"not {mask.dtype} of shape {mask.shape}")
        if seed is None and not self._seeded:
            seed = entropy_seed()
        self._seeded = True
        groups = self._seed_groups(seed, mask)
        if isinstance(seed, (int, np.integer)):
            super().reset(seed=int(seed))
        wire_options = structs.to_struct(options, "options")
        answers = []
        for seeds, group_mask in groups:
            request = env_service_pb2.VectorResetRequest(handle=self._handle,
                                                         options=wire_options)
            if isinstance(seeds, list):
                request.seeds.extend(seeds)
            elif seeds is not None:
                request.seed = seeds
            if group_mask is not None:
                request.reset_mask.extend(group_mask.tolist())
            response = self._call("vector_reset", request)
            answers.append((group_mask, self._batch_infos(response)))
        observations = tensors.to_numpy(response.observations)
        if len(answers) == 1:
            return observations, answers[0][1]
        return observations, vector_info.merge_masked(answers, self.num_envs)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          dict[str, Any]]:
        """Steps every copy with its action (actions stacked: (num_envs, *single shape)):
        (observations, rewards, terminations, truncations, infos), one entry per copy."""
        request = env_service_pb2.VectorStepRequest(
            handle=self._handle,
            actions=space_proto.element_to_tensor(self.action_space, actions, compat.spaces))
        response = self._call("vector_step", request)
        return (tensors.to_numpy(response.observations),
                np.array(response.rewards, dtype=np.float64),
                np.array(response.terminations, dtype=np.bool_),
                np.array(response.truncations, dtype=np.bool_),
                self._batch_infos(response))

    def render(self) -> None:
        """The copies of a vector environment do not render."""
        return None

    def close(self, **kwargs: Any) -> None:
        """Closes every copy on the server; calling it again does nothing."""
        if self.closed:
            return
        self.closed = True
        self._finalizer.detach()
        self._release(quietly=False)

    def __enter__(self) -> RemoteVectorEnv:
        return self

    def __exit__(self, *exc_info: Any) -> bool:
        self.close()
        return False

    def __reduce_ex__(self, protocol: Any) -> Any:
        raise TypeError(
            f"a RemoteVectorEnv ({self._name()}) cannot be pickled or copied: it is a handle on "
            f"environments that live in the server at {self._connection.target}, whose episodes "
            "cannot travel; pass a function that makes one instead")

    @property
    def handle(self) -> str:
        """The server's opaque handle of the copies."""
        return self._handle

    def reconnect(self, timeout: float = reconnect.DEFAULT_RECONNECT_SECONDS) -> None:
        """Makes the copies again after their server went away, as RemoteEnv.reconnect: the
        same id, number of copies, kwargs, time limit and autoreset mode; every copy's episode
        is lost, so reset() comes next."""
        if self.closed:
            raise self._connection.error(grpc.StatusCode.FAILED_PRECONDITION,
                                         "this client closed the copies; make new ones",
                                         f"reconnect of {self._name()}")
        self._transport.close()
        made = reconnect.remake(self._connection, self._handle, self._make_request,
                                f"Make of {self._name()} again", timeout)
        self._handle = self._release.handle = made.handle
        self._seeded = False

    def _seed_groups(self, seed: Any, mask: np.ndarray | None) -> list[tuple[
            int | list[int] | None, np.ndarray | None]]:
        """The VectorReset calls that give each copy its seed, as (seed, mask) pairs: an int
        (copy i with seed + i) or None for an int or no seed; for a list, the copies it seeds
        in one call with their seeds, and those whose entry is None in another, unseeded."""
        if seed is None or isinstance(seed, (int, np.integer)):
            return [(check_seed(seed), mask)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"{len(seeds)} seeds for {self.num_envs} copies")
        checked = [check_seed(copy_seed) for copy_seed in seeds]
        selected = np.ones(self.num_envs, dtype=np.bool_) if mask is None else mask
        seeded = selected & np.array([s is not None for s in checked], dtype=np.bool_)
        unseeded = selected & ~seeded
        # A copy the call leaves alone ignores its entry of the list.
        wire_seeds = [0 if s is None else s for s in checked]
        groups: list[tuple[int | list[int] | None, np.ndarray | None]] = []
        if seeded.any():
            groups.append((wire_seeds, None if seeded.all() else seeded))
        if unseeded.any():
            groups.append((None, None if unseeded.all() else unseeded))
        return groups

    def _batch_infos(self, response: Any) -> dict[str, Any]:
        """The batched infos of a VectorReset or VectorStep answer: the keys left per copy
        batched one copy at a time, the packed ones taken as the arrays they are."""
        per_copy = [structs.info_from_struct(info) for info in response.infos]
        for info in per_copy:
            if "final_obs" in info:
                info["final_obs"] = self._single_observation(info["final_obs"])
        infos = vector_info.batch_infos(per_copy, self.num_envs)
        for packed in response.packed_infos:
            values = tensors.to_numpy(packed.values)
            present = (np.array(packed.present_flags, dtype=np.bool_) if packed.present_flags
                       else np.ones(self.num_envs, dtype=np.bool_))
            if values.shape[:1] != (self.num_envs,) or present.shape != (self.num_envs,):
                raise ValueError(f"packed info {packed.key!r} has shape {values.shape} and "
                                 f"{present.size} flags for {self.num_envs} copies")
            if packed.key == "final_obs":
                values = self._final_observations(values, present)
            vector_info.add_packed(infos, packed.key, values, present)
        return infos

    def _final_observations(self, values: np.ndarray, present: np.ndarray) -> np.ndarray:
        """Packed final observations as Gymnasium keeps them: an object array of the copies'
        observations, None for the copies whose episode did not end."""
        observations = np.full(self.num_envs, fill_value=None, dtype=object)
        for index in np.flatnonzero(present):
            observations[index] = self._single_observation(values[index])
        return observations

    def _single_observation(self, value: Any) -> Any:
        """A final observation (nested lists of numbers in the info) as reset returns one."""
        space = self.single_observation_space
        array = np.asarray(value, dtype=space.dtype).reshape(space.shape)
        return array[()] if array.ndim == 0 else array

    def _name(self) -> str:
        return self._release.name

    def _call(self, kind: str, request: Any) -> Any:
        method = _CALL_NAMES[kind]
        if self.closed:
            raise self._connection.error(grpc.StatusCode.FAILED_PRECONDITION,
                                         "this client closed the environments; make new ones",
                                         f"{method} on {self._name()}")
        return self._transport.call(kind, request, f"{method} on {self._name()}")


def make_vec(env_id: str, num_envs: int = 1, target: str | Connection = DEFAULT_TARGET,
             **kwargs: Any) -> RemoteVectorEnv:
    """gymnasium.make_vec over the wire: RemoteVectorEnv(env_id, num_envs, target, **kwargs)."""
    return RemoteVectorEnv(env_id, num_envs, target, **kwargs)
