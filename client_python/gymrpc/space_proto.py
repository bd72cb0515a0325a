"""gymrpc.v1.Space messages -> space objects, and space elements -> Tensor messages.

The spaces are built from whichever module compat chose (gymnasium.spaces or gymrpc.spaces),
through the constructor signatures both share. Actions are put in the form the contract says
they travel in (an int64 scalar for Discrete, a float tensor of the Box's shape, an int64
vector for MultiDiscrete), converting only what converts without loss; anything else goes as it
is, so that the server refuses it with INVALID_ARGUMENT and a message naming what is allowed,
as Gymnasium's `contains` would refuse it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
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
    """An observation as an array of its shape, or a numpy scalar for a scalar (the reader
    observation_reader makes for a Discrete space turns that into an int)."""
    array = tensors.to_numpy(tensor)
    return array[()] if array.ndim == 0 else array


def observation_reader(space: Any, spaces: ModuleType) -> Callable[[tensor_pb2.Tensor], Any]:
    """The function that turns an observation tensor of `space` into what Gymnasium's
    environments return, made once per environment so each step reads with no dispatch.

    Discrete: a Python int, as Gymnasium's toy-text environments return (Taxi's `int(s)`). Box
    of float32: a writable float32 array of the space's shape. Anything else, and a tensor
    other than the space's (which only a broken server sends), goes through
    observation_from_tensor, which checks it.
    """
    if isinstance(space, spaces.Discrete):
        def read_discrete(tensor: tensor_pb2.Tensor) -> Any:
            if tensor.dtype == tensor_pb2.DTYPE_INT64 and len(tensor.int64_values) == 1 and (
                    not tensor.shape):
                return int(tensor.int64_values[0])
            value = observation_from_tensor(tensor)
            return int(value) if np.ndim(value) == 0 else value
        return read_discrete
    if isinstance(space, spaces.Box) and space.dtype == np.float32:
        shape = tuple(space.shape)
        size = math.prod(shape)

        def read_box(tensor: tensor_pb2.Tensor) -> Any:
            values = tensor.float32_values
            if tensor.dtype == tensor_pb2.DTYPE_FLOAT32 and len(values) == size and (
                    tuple(tensor.shape) == shape):
                return np.fromiter(values, np.float32, size).reshape(shape)
            return observation_from_tensor(tensor)
        return read_box
    return observation_from_tensor


def action_writer(space: Any, spaces: ModuleType,
                  clip: bool = False) -> Callable[[tensor_pb2.Tensor, Any], None]:
    """The function that writes an action for `space` into a Tensor message in place (with
    element_to_tensor's conversions), made once per environment, so that a step fills the same
    request every time: an integer for a Discrete space goes straight into its int64 scalar. With
    `clip`, a Box action is clipped into the space first, as Gymnasium's Pendulum clips its
    torque (NaN stays NaN, for the server to refuse).
    """
    if isinstance(space, spaces.Discrete):
        def write_discrete(tensor: tensor_pb2.Tensor, action: Any) -> None:
            if isinstance(action, (int, np.integer)) and not isinstance(action, (bool, np.bool_)):
                values = tensor.int64_values
                if tensor.dtype == tensor_pb2.DTYPE_INT64 and len(values) == 1 and (
                        not tensor.shape):
                    values[0] = int(action)
                    return
                tensor.Clear()  # a first step, or after an action of another kind
                tensor.dtype = tensor_pb2.DTYPE_INT64
                tensor.int64_values.append(int(action))
                return
            tensor.CopyFrom(element_to_tensor(space, action, spaces))
        return write_discrete

    def write(tensor: tensor_pb2.Tensor, action: Any) -> None:
        if clip:
            array = np.asarray(action)
            if array.dtype.kind in "iub" or array.dtype == np.float16:
                array = array.astype(space.dtype)
            if array.dtype.kind == "f" and array.shape == space.shape:
                action = np.clip(array, space.low, space.high).astype(array.dtype, copy=False)
        tensor.CopyFrom(element_to_tensor(space, action, spaces))
    return write
