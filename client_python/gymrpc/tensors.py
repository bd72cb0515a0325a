"""numpy arrays <-> gymrpc.v1.Tensor, the typed arrays observations and actions travel as.

Every wire dtype maps to one numpy dtype and back, so an observation arrives as the array
Gymnasium would return (a float32 CartPole state, an int64 Taxi state) and an action leaves in
the type the server checks it against.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from gymrpc.v1 import tensor_pb2

# For each wire dtype, the Tensor field holding its values and the numpy dtype it is.
_FIELDS: dict[int, tuple[str, np.dtype]] = {
    tensor_pb2.DTYPE_FLOAT32: ("float32_values", np.dtype(np.float32)),
    tensor_pb2.DTYPE_FLOAT64: ("float64_values", np.dtype(np.float64)),
    tensor_pb2.DTYPE_INT32: ("int32_values", np.dtype(np.int32)),
    tensor_pb2.DTYPE_INT64: ("int64_values", np.dtype(np.int64)),
    tensor_pb2.DTYPE_UINT8: ("uint8_values", np.dtype(np.uint8)),
    tensor_pb2.DTYPE_BOOL: ("bool_values", np.dtype(np.bool_)),
}
_WIRE_DTYPES: dict[np.dtype, int] = {dtype: wire for wire, (_, dtype) in _FIELDS.items()}


def numpy_dtype(wire_dtype: int) -> np.dtype:
    """Returns the numpy dtype of a wire DType; ValueError for one this client does not know."""
    try:
        return _FIELDS[wire_dtype][1]
    except KeyError:
        raise ValueError(f"unknown tensor dtype {_dtype_name(wire_dtype)}; this client knows "
                         f"{', '.join(str(d) for d in _WIRE_DTYPES)}") from None


def wire_dtype(dtype: Any) -> int:
    """Returns the wire DType of a numpy dtype that travels as it is; ValueError otherwise."""
    try:
        return _WIRE_DTYPES[np.dtype(dtype)]
    except KeyError:
        raise ValueError(f"no tensor dtype for numpy dtype {np.dtype(dtype)}") from None


def _dtype_name(wire_dtype: int) -> str:
    try:
        return tensor_pb2.DType.Name(wire_dtype)
    except ValueError:
        return str(wire_dtype)


def to_numpy(tensor: tensor_pb2.Tensor) -> np.ndarray:
    """Returns a Tensor message as a numpy array of its shape (0-d for a scalar).

    Raises ValueError for a tensor whose value count does not match its shape, which only a
    broken server would send.
    """
    field, dtype = _FIELDS.get(tensor.dtype, (None, None))
    if field is None:
        numpy_dtype(tensor.dtype)  # raises, naming the dtype
    shape = tuple(tensor.shape)
    if tensor.dtype == tensor_pb2.DTYPE_UINT8:
        # bytearray makes the array writable, as the arrays Gymnasium returns are.
        values = np.frombuffer(bytearray(tensor.uint8_values), dtype=np.uint8)
    else:
        values = np.array(getattr(tensor, field), dtype=dtype)
    if values.size != math.prod(shape):
        raise ValueError(f"a {_dtype_name(tensor.dtype)} tensor of shape {list(shape)} holds "
                         f"{values.size} values, not {math.prod(shape)}")
    return values.reshape(shape)


def _wire_array(value: Any) -> np.ndarray:
    """Returns `value` as an array of a dtype that travels, converting only without loss.

    Narrower integers widen to int64 and float16 to float32; anything else (complex, strings,
    objects, uint64 beyond int64) is a TypeError naming the dtype.
    """
    array = np.asarray(value)
    if array.dtype in _WIRE_DTYPES:
        return array
    if array.dtype.kind in "iu":
        if array.dtype == np.uint64 and array.size and array.max() > np.uint64(2**63 - 1):
            raise TypeError("uint64 values beyond int64's range cannot travel as a tensor")
        return array.astype(np.int64)
    if array.dtype == np.float16:
        return array.astype(np.float32)
    raise TypeError(f"no tensor dtype for numpy dtype {array.dtype}; tensors hold "
                    f"{', '.join(str(d) for d in _WIRE_DTYPES)}")


def from_numpy(value: Any) -> tensor_pb2.Tensor:
    """Returns a numpy array, numpy scalar or Python number as a Tensor message (row-major)."""
    array = _wire_array(value)
    wire = _WIRE_DTYPES[array.dtype]
    tensor = tensor_pb2.Tensor(dtype=wire, shape=array.shape)
    if wire == tensor_pb2.DTYPE_UINT8:
        tensor.uint8_values = np.ascontiguousarray(array).tobytes()
    else:
        getattr(tensor, _FIELDS[wire][0]).extend(array.ravel().tolist())
    return tensor
