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

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> Any:
        """Gymnasium seeds `np_random` here; RemoteEnv's generator lives on the server."""
        return None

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

    def reset(self, *, seed: Any = None, options: dict[str, Any] | None = None) -> Any:
        """Gymnasium seeds `np_random` here; the copies' generators live on the server."""
        return None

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
