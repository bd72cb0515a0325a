'use strict';
// gymrpc.v1.Space messages as Gymnasium's spaces: their names, random elements, membership,
// and how an element travels as an action.

const { toTensor } = require('./tensor');

// The elements of a JavaScript value: a tensor's data, an array, or a lone number.
function elementsOf(value) {
  if (value !== null && typeof value === 'object' && 'data' in value) return Array.from(value.data);
  if (typeof value === 'object' && value !== null && Symbol.iterator in value) {
    return Array.from(value);
  }
  return [value];
}

// Python's repr of a tuple of extents: (), (4,), (2, 3).
function tupleRepr(extents) {
  if (extents.length === 1) return `(${extents[0]},)`;
  return `(${extents.join(', ')})`;
}

// Names a space as Gymnasium (and examples/random_agent.py) print it, e.g. Discrete(500).
function describe(space) {
  if (space.space === 'discrete') {
    const start = Number(space.discrete.start);
    return `Discrete(${space.discrete.n}${start ? `, start=${start}` : ''})`;
  }
  if (space.space === 'multi_discrete') {
    return `MultiDiscrete([${space.multi_discrete.nvec.join(', ')}])`;
  }
  return `Box(shape=${tupleRepr(space.box.shape.map(Number))})`;
}

// The smallest value of each element of a MultiDiscrete space (all 0 when unset).
function multiDiscreteStarts(space) {
  const { nvec, starts } = space.multi_discrete;
  return starts.length ? starts.map(Number) : nvec.map(() => 0);
}

// Draws a random element of a space from `rng` (an Rng), draw for draw as
// examples/random_agent.py draws it from numpy's default_rng and C++'s Space::Sample does.
// Box elements are drawn uniformly between their bounds, which action spaces have.
function sample(space, rng) {
  if (space.space === 'discrete') {
    return Number(space.discrete.start) + rng.integers(0, Number(space.discrete.n));
  }
  if (space.space === 'multi_discrete') {
    const starts = multiDiscreteStarts(space);
    const draws = space.multi_discrete.nvec.map((n) => rng.integers(0, Number(n)));
    return draws.map((draw, i) => starts[i] + draw);
  }
  const { low, high, shape, dtype } = space.box;
  const values = low.map((lowest, i) => rng.uniform(lowest, high[i]));
  if (dtype === 'DTYPE_FLOAT64') {
    return { dtype: 'float64', shape: shape.map(Number), data: Float64Array.from(values) };
  }
  return { dtype: 'float32', shape: shape.map(Number), data: Float32Array.from(values) };
}

// True when `value` (a number, BigInt, array or { data }) is an element of the space.
function contains(space, value) {
  const elements = elementsOf(value);
  if (space.space === 'discrete') {
    if (elements.length !== 1 || !Number.isInteger(Number(elements[0]))) return false;
    const offset = Number(elements[0]) - Number(space.discrete.start);
    return offset >= 0 && offset < Number(space.discrete.n);
  }
  if (space.space === 'multi_discrete') {
    const { nvec } = space.multi_discrete;
    const starts = multiDiscreteStarts(space);
    return elements.length === nvec.length && elements.every((element, i) => {
      const offset = Number(element) - starts[i];
      return Number.isInteger(offset) && offset >= 0 && offset < Number(nvec[i]);
    });
  }
  const { low, high } = space.box;
  return elements.length === low.length &&
      elements.every((element, i) => element >= low[i] && element <= high[i]);
}

// Returns an element of the action space as the Tensor message the contract asks for: an
// int64 scalar for Discrete, an int64 vector for MultiDiscrete, a float tensor of the Box's
// dtype and shape. A ready Tensor message ({ dtype: 'DTYPE_...', ... }) goes as it is.
function actionTensor(space, action) {
  if (action && typeof action.dtype === 'string' && action.dtype.startsWith('DTYPE_')) {
    return action;
  }
  const elements = elementsOf(action);
  if (space.space === 'discrete') return toTensor('DTYPE_INT64', [], elements);
  if (space.space === 'multi_discrete') {
    return toTensor('DTYPE_INT64', [elements.length], elements);
  }
  return toTensor(space.box.dtype, space.box.shape, elements);
}

module.exports = { describe, sample, contains, actionTensor };
