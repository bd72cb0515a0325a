'use strict';
// google.protobuf.Struct <-> plain JavaScript objects: how info, kwargs and reset options
// travel. (protobufjs' built-in struct.proto names the Value members in camelCase, numberValue
// and so on, even with keepCase, so those are the names used here.)

// Returns a google.protobuf.Value message as a JavaScript value.
function fromValue(value) {
  switch (value.kind) {
    case 'nullValue':
      return null;
    case 'numberValue':
    case 'stringValue':
    case 'boolValue':
      return value[value.kind];
    case 'structValue':
      return fromStruct(value.structValue);
    case 'listValue':
      return (value.listValue.values || []).map(fromValue);
    default:
      throw new TypeError(`google.protobuf.Value of unknown kind ${value.kind}`);
  }
}

// Returns a google.protobuf.Struct message as a plain object ({} when unset).
function fromStruct(struct) {
  const object = {};
  for (const [key, value] of Object.entries((struct && struct.fields) || {})) {
    object[key] = fromValue(value);
  }
  return object;
}

// Returns a JSON-like JavaScript value as a google.protobuf.Value message.
function toValue(value) {
  if (value === null) return { nullValue: 'NULL_VALUE' };
  switch (typeof value) {
    case 'number':
      return { numberValue: value };
    case 'string':
      return { stringValue: value };
    case 'boolean':
      return { boolValue: value };
    case 'object':
      if (Array.isArray(value)) return { listValue: { values: value.map(toValue) } };
      return { structValue: toStruct(value) };
    default:
      throw new TypeError(`a ${typeof value} cannot travel in a google.protobuf.Struct`);
  }
}

// Returns a plain object as a google.protobuf.Struct message.
function toStruct(object) {
  const fields = {};
  for (const [key, value] of Object.entries(object || {})) fields[key] = toValue(value);
  return { fields };
}

module.exports = { fromStruct, toStruct };
