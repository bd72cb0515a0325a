#!/usr/bin/env python3
"""Prints the numpy reference values that tests/unit/rng_test.cc compares against.

gymrpc::Rng must draw exactly what np.random.default_rng(seed) draws, so the
expected numbers come from numpy itself. Run this with an interpreter that has
numpy, paste its output over the kNumpyReferences table in rng_test.cc (from
the comment naming this script to the end of the table) and clang-format it:

    python3 tests/unit/rng_numpy_reference.py

Every list starts from a fresh default_rng(seed), except `mixed`, which is one
generator used for a sequence of different calls (see MIXED below).
"""

import numpy as np

SEEDS = [0, 42, 2**63 + 12345]
N = 8  # Draws per list; must match kDraws in rng_test.cc.

# (field name, C++ element type, one draw from a Generator). Ranges of 3 * 2**30
# and 3 * 2**62 values make Lemire's method reject about a quarter of the draws,
# so its rejection loops get exercised.
LISTS = [
    ("raw", "uint64", lambda g: g.bit_generator.random_raw()),
    ("random", "double", lambda g: g.random()),
    ("uniform", "double", lambda g: g.uniform(-0.05, 0.05)),
    ("int6", "int64", lambda g: g.integers(6)),
    ("int2", "int64", lambda g: g.integers(2)),
    ("int500", "int64", lambda g: g.integers(500)),
    ("int_signed", "int64", lambda g: g.integers(-10, 10)),
    ("int_reject32", "int64", lambda g: g.integers(3 * 2**30)),
    ("int2pow32", "int64", lambda g: g.integers(2**32)),
    ("int_large", "int64", lambda g: g.integers(2**40 + 7)),
    ("int_reject64", "int64", lambda g: g.integers(-(2**63), 2**62)),
    ("int_full", "int64", lambda g: g.integers(-(2**63), 2**63 - 1)),
]

# One generator, these calls in this order. The 32-bit draws (ranges < 2**32)
# share the bit generator's buffered half of a 64-bit output across calls,
# while random(), uniform() and the 64-bit draws bypass it.
MIXED = [
    ("int6", "int64", lambda g: g.integers(6)),
    ("random", "double", lambda g: g.random()),
    ("int6_again", "int64", lambda g: g.integers(6)),
    ("int_large", "int64", lambda g: g.integers(2**40 + 7)),
    ("int500", "int64", lambda g: g.integers(500)),
    ("raw", "uint64", lambda g: g.bit_generator.random_raw()),
    ("int500_again", "int64", lambda g: g.integers(500)),
    ("uniform", "double", lambda g: g.uniform(-0.05, 0.05)),
    ("int2pow32", "int64", lambda g: g.integers(2**32)),
    ("int2", "int64", lambda g: g.integers(2)),
    ("int_one", "int64", lambda g: g.integers(7, 8)),  # Draws nothing.
    ("int2_again", "int64", lambda g: g.integers(2)),
]


def literal(value, kind):
    """A C++ literal for value that compiles without warnings."""
    if kind == "double":
        return repr(float(value))  # Shortest repr: parses back to the same double.
    value = int(value)
    if kind == "uint64":
        return f"{value}ULL"
    if value == -(2**63):
        return "-9223372036854775807LL - 1"
    return f"{value}LL"


def main():
    print(f"// Printed by tests/unit/rng_numpy_reference.py (numpy {np.__version__}); regenerate "
          "rather than edit.")
    print("const NumpyReference kNumpyReferences[] = {")
    for seed in SEEDS:
        print("    {")
        print(f"        .seed = {literal(seed, 'uint64')},")
        for name, kind, draw in LISTS:
            g = np.random.default_rng(seed)
            values = ", ".join(literal(draw(g), kind) for _ in range(N))
            print(f"        .{name} = {{{values}}},")
        g = np.random.default_rng(seed)
        values = ", ".join(f".{name} = {literal(draw(g), kind)}" for name, kind, draw in MIXED)
        print(f"        .mixed = {{{values}}},")
        print("    },")
    print("};")


if __name__ == "__main__":
    main()
