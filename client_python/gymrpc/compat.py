"""Which Env base classes and spaces the client uses: Gymnasium's when it is importable.

With gymnasium installed, RemoteEnv is a gymnasium.Env and its spaces are gymnasium.spaces
objects, which is what Stable-Baselines3's and CleanRL's checks (isinstance(env.action_space,
gymnasium.spaces.Discrete), ...) need to accept a remote environment. Without it, the client
is self-contained: gymrpc.base and gymrpc.spaces stand in with the same interface. The choice
is made once, when gymrpc is first imported.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

try:
    import gymnasium
except ImportError:
    gymnasium = None

# True when the classes below are Gymnasium's.
GYMNASIUM: bool = gymnasium is not None

spaces: ModuleType
Env: type
VectorEnv: type
AutoresetMode: Any

if gymnasium is not None:
    import gymnasium.spaces
    import gymnasium.vector

    from gymrpc import base as _base

    spaces = gymnasium.spaces
    Env = gymnasium.Env
    VectorEnv = gymnasium.vector.VectorEnv
    # Gymnasium 1.0 autoresets on the next step only and has no AutoresetMode.
    AutoresetMode = getattr(gymnasium.vector, "AutoresetMode", _base.AutoresetMode)
else:
    from gymrpc import base as _base
    from gymrpc import spaces as _spaces

    spaces = _spaces
    Env = _base.Env
    VectorEnv = _base.VectorEnv
    AutoresetMode = _base.AutoresetMode
