"""Per-copy info dicts -> one batched info dict, as Gymnasium's vector environments return it.

Gymnasium 1.x gives the caller one dict, where info[key] is an array with an entry per copy and
info["_" + key] says which copies have that key (VectorEnv._add_info). CleanRL reads it that
way, e.g. info["final_info"]["episode"] behind the mask info["_final_info"]. The server sends
the keys of numbers and bools already batched, one tensor each (add_packed), and the others one
info per copy (batch_infos).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from gymrpc import structs


def _empty_array(value: Any, num_envs: int) -> np.ndarray:
    """The batch array for a key whose first value is `value` (Gymnasium's rule)."""
    if type(value) in (int, float, bool) or isinstance(value, np.number):
        return np.zeros(num_envs, dtype=type(value))
    if isinstance(value, np.ndarray):
        return np.zeros((num_envs, *value.shape), dtype=value.dtype)
    return np.full(num_envs, fill_value=None, dtype=object)


def add_info(infos: dict[str, Any], info: dict[str, Any], index: int,
             num_envs: int) -> dict[str, Any]:
    """Adds copy `index`'s `info` to the batched `infos` (in place) and returns it.

    Nested dicts are batched recursively; "final_obs" is kept as an object array of the copies'
    observations, as Gymnasium keeps it.
    """
    for key, value in info.items():
        if key == "final_obs":
            array = infos.get(key)
            if array is None:
                array = np.full(num_envs, fill_value=None, dtype=object)
            array[index] = value
        elif isinstance(value, dict):
            array = add_info(infos.get(key, {}), value, index, num_envs)
        else:
            array = infos.get(key)
            if array is None:
                array = _empty_array(value, num_envs)
            array[index] = value
        mask = infos.get(f"_{key}")
        if mask is None:
            mask = np.zeros(num_envs, dtype=np.bool_)
        mask[index] = True
        infos[key], infos[f"_{key}"] = array, mask
    return infos


def batch_infos(per_copy: list[dict[str, Any]], num_envs: int) -> dict[str, Any]:
    """The batched info of every copy's info, in order."""
    infos: dict[str, Any] = {}
    for index, info in enumerate(per_copy):
        add_info(infos, info, index, num_envs)
    return infos


def add_packed(infos: dict[str, Any], key: str, values: np.ndarray,
               present: np.ndarray) -> dict[str, Any]:
    """Adds a key that arrived batched (values: one row per copy, zeros where `present` is
    False) to `infos` (in place) and returns it, with the dtypes batch_infos gives the same
    values from per-copy infos: float64 for numbers (a Struct number is a double, whether it
    travelled packed as int64 or float64), int8 for "action_mask", bool for bools; an object
    array (final observations) is kept as it is.
    """
    if values.dtype != np.bool_ and values.dtype != object:
        values = values.astype(structs.info_array_dtype(key), copy=False)
    infos[key], infos[f"_{key}"] = values, present
    return infos


def merge_masked(answers: list[tuple[Any, dict[str, Any]]], num_envs: int) -> dict[str, Any]:
    """The batched info of one reset made of several masked ones (a list of seeds that needs
    several VectorReset calls): each answer's infos hold the copies it reset, marked by their
    "_key" masks, and the copies of every answer are put together."""
    merged: dict[str, Any] = {}
    for _, infos in answers:
        _merge_into(merged, infos, num_envs)
    return merged


def _merge_into(merged: dict[str, Any], infos: dict[str, Any], num_envs: int) -> None:
    for key, value in infos.items():
        if key.startswith("_") and key[1:] in infos:
            continue  # a mask, taken with its key
        mask = infos.get(f"_{key}", np.ones(num_envs, dtype=np.bool_))
        if key not in merged:
            merged[key] = ({} if isinstance(value, dict) else np.array(value, copy=True))
            merged[f"_{key}"] = np.zeros(num_envs, dtype=np.bool_)
        if isinstance(value, dict):
            _merge_into(merged[key], value, num_envs)
        else:
            merged[key][mask] = value[mask]
        merged[f"_{key}"] |= mask
