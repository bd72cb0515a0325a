'use strict';
// Loads gymrpc's contract, proto/gymrpc/v1/*.proto, at run time: no generated code, so this
// client sees exactly the files the server is built from.

const path = require('node:path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

// The repository's proto/ directory, the import root of the gymrpc/v1 files.
const PROTO_DIR = path.join(__dirname, '..', 'proto');

// How messages look in JavaScript:
// - keepCase: fields keep the proto's snake_case names (env_id, int64_values), as in every
//   other language's docs and the proto comments;
// - longs: String: 64-bit integers arrive as decimal strings, never as rounded numbers;
// - enums: String: enum values are their names ('DTYPE_INT64');
// - defaults: true: unset scalars read as their proto3 defaults (a reward of 0 is 0, not
//   undefined);
// - oneofs: true: each oneof gets a field naming the member that is set (space, frame, kind).
const LOADER_OPTIONS = {
  keepCase: true,
  longs: String,
  enums: String,
  defaults: true,
  oneofs: true,
  includeDirs: [PROTO_DIR],
};

let envServiceClass;

// Returns the client class of gymrpc.v1.EnvService (loaded once, on first use).
function envService() {
  if (!envServiceClass) {
    const definition = protoLoader.loadSync('gymrpc/v1/env_service.proto', LOADER_OPTIONS);
    envServiceClass = grpc.loadPackageDefinition(definition).gymrpc.v1.EnvService;
  }
  return envServiceClass;
}

module.exports = { envService, PROTO_DIR };
