'use strict';
// gymrpc.v1.Tensor <-> JavaScript values. A scalar tensor (shape []) is a plain number (or
// boolean); any other is { dtype, shape, data }, with dtype named as numpy names it and data
// the row-major values.

// For each wire dtype: its numpy name, the Tensor field holding its values, and how data is
// held in JavaScript (a typed array where one fits the values exactly).
const DTYPES = {
  DTYPE_FLOAT32: { name: 'float32', field: 'float32_values', array: Float32Array },
  DTYPE_FLOAT64: { name: 'float64', field: 'float64_values', array: Float64Array },
  DTYPE_INT32: { name: 'int32', field: 'int32_values', array: Int32Array },
  // int64 values travel as decimal strings (proto.js); see toInteger.
  DTYPE_INT64: { name: 'int64', field: 'int64_values', array: Array },
  DTYPE_UINT8: { name: 'uint8', field: 'uint8_values', array: Uint8Array },
  DTYPE_BOOL: { name: 'bool', field: 'bool_values', array: Array },
};

// A 64-bit integer from the wire: a number when it is exact as one, a BigInt otherwise.
function toInteger(decimal) {
  const value = BigInt(decimal);
  const number = Number(value);
  return Number.isSafeInteger(number) ? number : value;
}

// Returns a Tensor message as a JavaScript value (a scalar for shape []).
function fromTensor(tensor) {
  const kind = DTYPES[tensor.dtype];
  if (!kind) throw new TypeError(`tensor of unknown dtype ${tensor.dtype}`);
  const raw = tensor[kind.field];
  const values = tensor.dtype === 'DTYPE_INT64' ? raw.map(toInteger) : raw;
  const shape = tensor.shape.map(Number);
  if (shape.length === 0) return values[0];
  return { dtype: kind.name, shape, data: kind.array.from(values) };
}

// Returns a Tensor message of `dtype` (a wire name, e.g. 'DTYPE_INT64') from row-major values.
function toTensor(dtype, shape, values) {
  const kind = DTYPES[dtype];
  if (!kind) throw new TypeError(`no tensor dtype ${dtype}`);
  let wireValues = Array.from(values);
  if (dtype === 'DTYPE_INT64') wireValues = wireValues.map((value) => BigInt(value).toString());
  if (dtype === 'DTYPE_UINT8') wireValues = Buffer.from(wireValues);
  return { dtype, shape: shape.map((extent) => String(extent)), [kind.field]: wireValues };
}

module.exports = { fromTensor, toTensor };
