"""Python dicts <-> google.protobuf.Struct, how kwargs, reset options and info travel.

A Struct holds what JSON holds: numbers (as doubles), strings, bools, None, lists and nested
dicts. Going out, numpy values are turned into those (an array into a list, a numpy scalar into
its Python number), so `options={"low": np.float32(-0.1)}` works as it does with Gymnasium;
coming back, a Struct is a plain dict whose numbers are floats, and an info dict has its lists
of numbers as numpy arrays, as Gymnasium's environments return them (info_from_struct).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from google.protobuf import struct_pb2


def _plain(value: Any, path: str) -> Any:
    """Returns `value` with numpy arrays, numpy scalars and tuples made JSON-like."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {_key(key, path): _plain(item, f"{path}.{key}") for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(item, f"{path}[{index}]") for index, item in enumerate(value)]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(f"{path} is a {type(value).__name__}, which cannot travel in a "
                    "google.protobuf.Struct (numbers, strings, bools, None, lists, dicts)")


def _key(key: Any, path: str) -> str:
    if not isinstance(key, str):
        raise TypeError(f"{path} has the key {key!r}; Struct keys are strings")
    return key


def to_struct(mapping: Mapping[str, Any] | None, name: str = "kwargs") -> struct_pb2.Struct:
    """Returns a dict as a Struct; `name` says which argument a TypeError is about."""
    struct = struct_pb2.Struct()
    if mapping:
        struct.update(_plain(mapping, name))
    return struct


def from_value(value: struct_pb2.Value) -> Any:
    """Returns a Value as a Python value: None, float, str, bool, list or dict.

    Written out rather than json_format's, which turns whole numbers into ints and refuses
    infinities, while a number on the wire is a double, infinite or not.
    """
    kind = value.WhichOneof("kind")
    if kind == "number_value":
        return value.number_value
    if kind == "string_value":
        return value.string_value
    if kind == "bool_value":
        return value.bool_value
    if kind == "struct_value":
        return from_struct(value.struct_value)
    if kind == "list_value":
        return [from_value(item) for item in value.list_value.values]
    return None


def from_struct(struct: struct_pb2.Struct) -> dict[str, Any]:
    """Returns a Struct as a plain dict (numbers are floats, lists are lists)."""
    return {key: from_value(value) for key, value in struct.fields.items()}


def _numeric_array(value: list[Any]) -> np.ndarray | None:
    """`value` as a float64 array when it is a (nested, rectangular) list of numbers."""
    try:
        array = np.array(value, dtype=np.float64)
    except (ValueError, TypeError):
        return None
    # np.array also takes bools and strings of digits; keep only lists of real numbers.
    flat: list[Any] = list(value)
    while flat and isinstance(flat[0], list):
        flat = [item for sublist in flat for item in sublist]
    if any(isinstance(item, (bool, str)) or item is None for item in flat):
        return None
    return array


def info_array_dtype(key: str) -> type:
    """The dtype of an info's array of numbers: int8 for "action_mask" (Gymnasium's action masks
    are int8, the type Discrete.sample(mask=...) takes), float64 for every other key."""
    return np.int8 if key == "action_mask" else np.float64


def _info_value(key: str, value: Any) -> Any:
    if isinstance(value, dict):
        return {item_key: _info_value(item_key, item) for item_key, item in value.items()}
    if isinstance(value, list):
        array = _numeric_array(value)
        if array is None:
            return value
        return array.astype(info_array_dtype(key), copy=False)
    return value


def info_from_struct(struct: struct_pb2.Struct) -> dict[str, Any]:
    """Returns an environment's info: lists of numbers become float64 arrays ("action_mask"
    an int8 array, Gymnasium's mask type); everything else is as from_struct returns it."""
    if not struct.fields:
        return {}
    return {key: _info_value(key, value) for key, value in from_struct(struct).items()}
