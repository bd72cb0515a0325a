"""Discrete, Box and MultiDiscrete with gymnasium.spaces' behaviour, for when it is not installed.

RemoteEnv uses gymnasium.spaces whenever gymnasium is importable, so that Stable-Baselines3 or
CleanRL see the classes they check for. Without it, these classes stand in: the same
constructors, attributes (`n`, `start`, `low`, `high`, `nvec`, `shape`, `dtype`), `seed()`,
`sample()` and `contains()` as Gymnasium 1.x, drawing the same numbers from the same seed
(`np.random.default_rng`, which is what gymnasium.utils.seeding.np_random makes).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np


def np_random(seed: int | None = None) -> tuple[np.random.Generator, int]:
    """Returns a generator and the seed it was made from, as gymnasium.utils.seeding does.

    `seed` None draws one from the operating system's entropy; the returned int is then the
    entropy, so that the run can be repeated.
    """
    if seed is not None and not isinstance(seed, int):
        raise TypeError(f"a seed must be a Python int, not {type(seed).__name__}")
    if seed is not None and seed < 0:
        raise ValueError(f"a seed must be >= 0, not {seed}")
    seed_sequence = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(seed_sequence)), int(seed_sequence.entropy)


class Space:
    """The base of the spaces: a shape, a dtype and a generator for `sample()`."""

    def __init__(self, shape: Sequence[int] | None = None, dtype: Any = None,
                 seed: int | np.random.Generator | None = None):
        self._shape = None if shape is None else tuple(int(dim) for dim in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random: np.random.Generator | None = None
        if isinstance(seed, np.random.Generator):
            self._np_random = seed
        elif seed is not None:
            self.seed(seed)

    @property
    def shape(self) -> tuple[int, ...] | None:
        """The shape of an element; () for Discrete."""
        return self._shape

    @property
    def np_random(self) -> np.random.Generator:
        """The generator `sample()` draws from, seeded from entropy on first use."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed: int | None = None) -> list[int]:
        """Reseeds `sample()`; returns the seed used (drawn from entropy for None)."""
        self._np_random, used = np_random(seed)
        return [used]

    def sample(self, mask: Any = None, probability: Any = None) -> Any:
        """Returns a random element."""
        raise NotImplementedError

    def contains(self, x: Any) -> bool:
        """Returns whether `x` is an element."""
        raise NotImplementedError

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


def _check_mask(name: str, values: Any, n: int, dtype: Any) -> np.ndarray:
    """Checks a Discrete sample's mask or probability as Gymnasium does: an (n,) array."""
    if not isinstance(values, np.ndarray) or values.dtype != dtype or values.shape != (n,):
        raise ValueError(f"the {name} must be a numpy {np.dtype(dtype)} array of shape ({n},)")
    return values


class Discrete(Space):
    """The integers {start, ..., start + n - 1}; elements are np.int64 scalars."""

    def __init__(self, n: int, seed: int | np.random.Generator | None = None, start: int = 0):
        if not np.issubdtype(type(n), np.integer) or not np.issubdtype(type(start), np.integer):
            raise TypeError(f"Discrete needs integer n and start, not {n!r} and {start!r}")
        if n <= 0:
            raise ValueError(f"Discrete needs n >= 1, not {n}")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask: np.ndarray | None = None,
               probability: np.ndarray | None = None) -> np.int64:
        """A uniform element; with an int8 `mask`, one whose flag is 1 (start if none is).

        With a float64 `probability` of n entries summing to 1, element i is drawn with
        probability[i].
        """
        if mask is not None and probability is not None:
            raise ValueError("pass a mask or a probability, not both")
        if mask is not None:
            mask = _check_mask("mask", mask, int(self.n), np.int8)
            if not np.all((mask == 0) | (mask == 1)):
                raise ValueError(f"a mask holds only 0 and 1, not {mask}")
            allowed = np.flatnonzero(mask == 1)
            if allowed.size == 0:
                return self.start
            return self.start + self.np_random.choice(allowed)
        if probability is not None:
            probability = _check_mask("probability", probability, int(self.n), np.float64)
            if np.any(probability < 0) or np.any(probability > 1) or not np.isclose(
                    probability.sum(), 1):
                raise ValueError(f"probabilities lie in [0, 1] and sum to 1, not {probability}")
            return self.start + self.np_random.choice(np.arange(self.n), p=probability)
        return self.start + self.np_random.integers(self.n)

    def contains(self, x: Any) -> bool:
        """An int, or an integer numpy scalar or 0-d array, in range (a float is not)."""
        if isinstance(x, int):
            value = np.int64(x)
        elif isinstance(x, (np.generic, np.ndarray)) and (
                np.issubdtype(x.dtype, np.integer) and x.shape == ()):
            value = np.int64(x)
        else:
            return False
        return bool(self.start <= value < self.start + self.n)

    def __repr__(self) -> str:
        if self.start != 0:
            return f"Discrete({self.n}, start={self.start})"
        return f"Discrete({self.n})"

    def __eq__(self, other: Any) -> bool:
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    __hash__ = None


def _short_repr(values: np.ndarray) -> str:
    """One number for equal bounds, as Gymnasium prints Box(-1.0, 1.0, (3,), float32)."""
    if values.size != 0 and np.min(values) == np.max(values):
        return str(np.min(values))
    return str(values)


class Box(Space):
    """The arrays x of `shape` with low <= x <= high elementwise; bounds may be infinite."""

    def __init__(self, low: Any, high: Any, shape: Sequence[int] | None = None,
                 dtype: Any = np.float32, seed: int | np.random.Generator | None = None):
        if dtype is None:
            raise ValueError("Box needs a dtype")
        dtype = np.dtype(dtype)
        if dtype.kind not in "iufb":
            raise ValueError(f"Box holds integers, floats or bools, not {dtype}")
        if shape is not None:
            shape = tuple(int(dim) for dim in shape)
        elif isinstance(low, np.ndarray) and isinstance(high, np.ndarray):
            if low.shape != high.shape:
                raise ValueError(f"Box bounds of shapes {low.shape} and {high.shape}")
            shape = low.shape
        elif isinstance(low, np.ndarray) or isinstance(high, np.ndarray):
            shape = (low if isinstance(low, np.ndarray) else high).shape
        else:
            shape = (1,)
        self.dtype = dtype
        self.low, self.bounded_below = self._cast_bound("low", low, shape, -np.inf)
        self.high, self.bounded_above = self._cast_bound("high", high, shape, np.inf)
        if np.any(self.low > self.high):
            raise ValueError(f"Box needs low <= high, not low={self.low}, high={self.high}")
        super().__init__(shape, dtype, seed)

    def _cast_bound(self, name: str, bound: Any, shape: tuple[int, ...],
                    infinity: float) -> tuple[np.ndarray, np.ndarray]:
        """Returns a bound broadcast to `shape` in the Box's dtype, and where it is finite.

        As in Gymnasium, an infinite bound of a signed integer Box becomes the dtype's limit
        (an unsigned or bool one cannot be infinite), and NaN is refused.
        """
        values = np.asarray(bound, dtype=np.float64)
        try:
            values = np.broadcast_to(values, shape).copy()
        except ValueError:
            raise ValueError(f"Box {name} of shape {values.shape} does not fit shape "
                             f"{shape}") from None
        if np.any(np.isnan(values)):
            raise ValueError(f"Box {name} cannot be NaN: {values}")
        bounded = values != infinity
        infinite = ~bounded
        if self.dtype.kind in "ub" and np.any(infinite):
            raise ValueError(f"a {self.dtype} Box cannot have an infinite {name}")
        if self.dtype.kind in "iu":
            limits = np.iinfo(self.dtype)
            finite = values[bounded]
            if np.any((finite < float(limits.min)) | (finite > float(limits.max))):
                raise ValueError(f"Box {name} {values} is outside the range of {self.dtype}")
            cast = np.where(bounded, values, 0).astype(self.dtype)
            cast[infinite] = limits.min if infinity < 0 else limits.max
            return cast, bounded
        if self.dtype.kind == "f" and np.any(
                np.abs(values[bounded]) > float(np.finfo(self.dtype).max)):
            raise ValueError(f"Box {name} {values} is outside the range of {self.dtype}")
        return values.astype(self.dtype), bounded

    def is_bounded(self, manner: str = "both") -> bool:
        """Whether every element is bounded "below", "above" or on "both" sides."""
        below, above = bool(np.all(self.bounded_below)), bool(np.all(self.bounded_above))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError(f"manner is 'both', 'below' or 'above', not {manner!r}")

    def sample(self, mask: None = None, probability: None = None) -> np.ndarray:
        """A random element: uniform where both bounds are finite, normal where neither is,
        and a shifted exponential where one is (Gymnasium's rule)."""
        if mask is not None or probability is not None:
            raise ValueError("Box.sample takes no mask or probability")
        high = self.high if self.dtype.kind == "f" else self.high.astype(np.int64) + 1
        sample = np.empty(self.shape)
        unbounded = ~self.bounded_below & ~self.bounded_above
        upper_bounded = ~self.bounded_below & self.bounded_above
        lower_bounded = self.bounded_below & ~self.bounded_above
        bounded = self.bounded_below & self.bounded_above
        sample[unbounded] = self.np_random.normal(size=unbounded[unbounded].shape)
        sample[lower_bounded] = (self.np_random.exponential(size=lower_bounded[lower_bounded].shape)
                                 + self.low[lower_bounded])
        sample[upper_bounded] = (-self.np_random.exponential(
            size=upper_bounded[upper_bounded].shape) + high[upper_bounded])
        sample[bounded] = self.np_random.uniform(low=self.low[bounded], high=high[bounded],
                                                 size=bounded[bounded].shape)
        if self.dtype.kind in "iub":
            sample = np.clip(np.floor(sample), self.low, self.high)
        return sample.astype(self.dtype)

    def contains(self, x: Any) -> bool:
        """An array of this shape within the bounds, of a dtype that casts to this one safely.

        So a float64 array is not in a float32 Box, as in Gymnasium; a list is converted first.
        """
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return (f"Box({_short_repr(self.low)}, {_short_repr(self.high)}, {self.shape}, "
                f"{self.dtype})")

    def __eq__(self, other: Any) -> bool:
        return (isinstance(other, Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.allclose(self.low, other.low)
                and np.allclose(self.high, other.high))

    __hash__ = None


class MultiDiscrete(Space):
    """Arrays whose element i is in {start[i], ..., start[i] + nvec[i] - 1}."""

    def __init__(self, nvec: Any, dtype: Any = np.int64,
                 seed: int | np.random.Generator | None = None, start: Any = None):
        self.nvec = np.array(nvec, dtype=dtype, copy=True)
        if start is None:
            self.start = np.zeros(self.nvec.shape, dtype=dtype)
        else:
            self.start = np.array(start, dtype=dtype, copy=True)
        if self.start.shape != self.nvec.shape:
            raise ValueError(f"MultiDiscrete start of shape {self.start.shape} for nvec of "
                             f"shape {self.nvec.shape}")
        if not np.all(self.nvec > 0):
            raise ValueError(f"MultiDiscrete needs every nvec >= 1, not {self.nvec}")
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask: None = None, probability: None = None) -> np.ndarray:
        """A uniform element (masks are not supported by this stand-in; Gymnasium's has them)."""
        if mask is not None or probability is not None:
            raise NotImplementedError("MultiDiscrete.sample with a mask or probability needs "
                                      "gymnasium")
        return ((self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype)
                + self.start)

    def contains(self, x: Any) -> bool:
        """An array (or sequence) of nvec's shape with every entry in its range."""
        if isinstance(x, Sequence):
            x = np.array(x)
        return bool(isinstance(x, np.ndarray) and x.shape == self.shape and x.dtype != object
                    and np.all(self.start <= x) and np.all(x - self.start < self.nvec))

    def __repr__(self) -> str:
        if np.any(self.start != 0):
            return f"MultiDiscrete({self.nvec}, start={self.start})"
        return f"MultiDiscrete({self.nvec})"

    def __eq__(self, other: Any) -> bool:
        return (isinstance(other, MultiDiscrete) and self.dtype == other.dtype
                and self.shape == other.shape and bool(np.all(self.nvec == other.nvec))
                and bool(np.all(self.start == other.start)))

    __hash__ = None
