"""gymrpc.v1.Space messages -> space objects, and space elements -> Tensor messages.

The spaces are built from whichever module compat chose (gymnasium.spaces or gymrpc.spaces),
through the constructor signatures both share. Actions are put in the form the contract says
they travel in (an int64 scalar for Discrete, a float tensor of the Box's shape, an int64
vector for MultiDiscrete), converting only what converts without loss; anything else goes as it
is, so that the server refuses it with INVALID_ARGUMENT and a message naming what is allowed,
as Gymnasium's `contains` would refuse it.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

from gymrpc import tensors
from gymrpc.v1 import spaces_pb2, tensor_pb2


def space_from_proto(message: spaces_pb2.Space, spaces: ModuleType) -> Any:
    """Returns the space object of a Space message, built with `spaces`' classes."""
    kind = message.WhichOneof("space")
    if kind == "discrete":
        return spaces.Discrete(int(message.discrete.n), start=int(message.discrete.start))
    if kind == "box":
        box = message.box
        dtype = tensors.numpy_dtype(box.dtype)
        shape = tuple(box.shape)
        # Bounds in the Box's own dtype, so Gymnasium does not warn about lost precision:
        # they were that dtype's values on the server.
        low = np.array(box.low, dtype=np.float64).reshape(shape).astype(dtype)
        high = np.array(box.high, dtype=np.float64).reshape(shape).astype(dtype)
        return spaces.Box(low=low, high=high, shape=shape, dtype=dtype)
    if kind == "multi_discrete":
        nvec = np.array(message.multi_discrete.nvec, dtype=np.int64)
        starts = np.array(message.multi_discrete.starts or [0] * len(nvec), dtype=np.int64)
        if np.any(starts != 0):
            return spaces.MultiDiscrete(nvec, start=starts)
        # Without `start`, for Gymnasium versions older than 1.0.
        return spaces.MultiDiscrete(nvec)
    raise ValueError(f"the server sent a space this client does not know ({kind}); update "
                     "the client")


def batch_space(space: Any, n: int, spaces: ModuleType) -> Any:
    """The space of n stacked elements, as gymnasium.vector.utils.batch_space makes it.

    Discrete(k, start=s) -> MultiDiscrete([k] * n, start=[s] * n); Box -> a Box of shape
    (n, *shape) with the bounds repeated; MultiDiscrete -> an integer Box of (n, *shape).
    """
    if isinstance(space, spaces.Discrete):
        return spaces.MultiDiscrete(np.full((n,), space.n, dtype=space.dtype),
                                    dtype=space.dtype,
                                    start=np.full((n,), space.start, dtype=space.dtype))
    if isinstance(space, spaces.Box):
        repeats = (n,) + (1,) * space.low.ndim
        return spaces.Box(low=np.tile(space.low, repeats), high=np.tile(space.high, repeats),
                          dtype=space.dtype)
    if isinstance(space, spaces.MultiDiscrete):
        repeats = (n,) + (1,) * space.nvec.ndim
        low = np.tile(space.start, repeats)
        return spaces.Box(low=low, high=low + np.tile(space.nvec, repeats) - 1,
                          dtype=space.dtype)
    raise TypeError(f"cannot batch {space!r}")


def element_to_tensor(space: Any, element: Any, spaces: ModuleType) -> tensor_pb2.Tensor:
    """Returns an element of `space` (or a stack of them) as the Tensor it travels as.

    Integers go as int64 for Discrete and MultiDiscrete; integers and bools go in the Box's
    dtype for a Box (np.array([1]) for Pendulum means 1.0). Floats for a Discrete space are
    left as floats for the server to refuse, as Gymnasium's Discrete.contains refuses them.
    """
    array = np.asarray(element)
    if isinstance(space, (spaces.Discrete, spaces.MultiDiscrete)):
        if array.dtype.kind in "iub" and array.dtype != np.int64:
            array = array.astype(np.int64)
    elif isinstance(space, spaces.Box):
        if array.dtype.kind in "iub" or array.dtype == np.float16:
            array = array.astype(space.dtype)
    return tensors.from_numpy(array)


def observation_from_tensor(tensor: tensor_pb2.Tensor) -> Any:
    """An observation as Gymnasium's environments return it.

    An array of its shape, and a numpy scalar for a scalar (np.int64 for Discrete, as
    Discrete.sample returns: hashable, so it can key a dict-based Q table, and an index).
    """
    array = tensors.to_numpy(tensor)
    return array[()] if array.ndim == 0 else array
