"""Stand-ins for gymnasium.Env, gymnasium.vector.VectorEnv and AutoresetMode.

When gymnasium is importable, RemoteEnv and RemoteVectorEnv subclass Gymnasium's own classes
(see compat.py). Without it, these give them the same shape: the class attributes Gymnasium
declares, `unwrapped` and Gymnasium's string forms. (Context-manager support, which
Gymnasium's classes also have, is RemoteEnv's and RemoteVectorEnv's own, so that it does not
depend on the version of gymnasium installed.)
"""

from __future__ import annotations

import enum
import math
from typing import Any

import numpy as np

from gymrpc import spaces


class AutoresetMode(enum.Enum):
    """What a copy of a vector environment does when its episode ends (Gymnasium 1.1's)."""

    # The next step resets the copy, ignoring its action (reward 0, flags false).
    NEXT_STEP = "NextStep"
    # The ending step resets the copy; the final observation and info are in the info.
    SAME_STEP = "SameStep"
    # No reset: the caller resets ended copies with options={"reset_mask": mask}.
    DISABLED = "Disabled"


class Env:
    """The part of gymnasium.Env's interface that RemoteEnv fills in."""

    metadata: dict[str, Any] = {"render_modes": []}
    render_mode: str | None = None
    spec: Any = None
    # Gymnasium 0.x's attribute, kept because some code still reads it.
    reward_range: tuple[float, float] = (-math.inf, math.inf)
    action_space: Any
    observation_space: Any
    _np_random: np.random.Generator | None = None
    _np_random_seed: int | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
        """Seeds `np_random` with `seed`, as Gymnasium's Env.reset does."""
        if seed is not None:
            self._np_random, self._np_random_seed = spaces.np_random(seed)
        return None

    @property
    def np_random(self) -> np.random.Generator:
        """Gymnasium's env.np_random: seeded by reset(seed=...), from entropy until then."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = spaces.np_random()
        return self._np_random

    @property
    def np_random_seed(self) -> int:
        """The seed np_random was made from."""
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = spaces.np_random()
        return self._np_random_seed

    def step(self, action: Any) -> Any:
        raise NotImplementedError

    def render(self) -> Any:
        raise NotImplementedError

    def close(self) -> None:
        """Frees what the environment holds; nothing here."""

    @property
    def unwrapped(self) -> Env:
        """The environment inside all wrappers: this one."""
        return self

    def __str__(self) -> str:
        if self.spec is None:
            return f"<{type(self).__name__} instance>"
        return f"<{type(self).__name__}<{self.spec.id}>>"


class VectorEnv:
    """The part of gymnasium.vector.VectorEnv's interface that RemoteVectorEnv fills in."""

    metadata: dict[str, Any] = {}
    render_mode: str | None = None
    spec: Any = None
    closed: bool = False
    num_envs: int
    observation_space: Any
    action_space: Any
    single_observation_space: Any
    single_action_space: Any
    _np_random: np.random.Generator | None = None
    _np_random_seed: int | None = None

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> Any:
        """Seeds `np_random` with an int `seed`, as Gymnasium's VectorEnv.reset does."""
        if seed is not None and not isinstance(seed, (list, tuple)):
            self._np_random, self._np_random_seed = spaces.np_random(seed)
        return None

    @property
    def np_random(self) -> np.random.Generator:
        """Gymnasium's envs.np_random: seeded by reset(seed=int), from entropy until then."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = spaces.np_random()
        return self._np_random

    def step(self, actions: Any) -> Any:
        raise NotImplementedError

    def render(self) -> Any:
        raise NotImplementedError

    def close(self, **kwargs: Any) -> None:
        """Frees what the environments hold; nothing here."""
        self.closed = True

    @property
    def unwrapped(self) -> VectorEnv:
        """The vector environment inside all wrappers: this one."""
        return self

    def __repr__(self) -> str:
        if self.spec is None:
            return f"{type(self).__name__}(num_envs={self.num_envs})"
        return f"{type(self).__name__}({self.spec.id}, num_envs={self.num_envs})"
