'use strict';
// RemoteEnvError: a failed call, with the server's gRPC status code and message kept, so that
// callers branch on the code (err.code === grpc.status.NOT_FOUND) and show people the message.

const grpc = require('@grpc/grpc-js');

// gRPC's code names by number (5 -> 'NOT_FOUND'), from grpc-js' own table.
const CODE_NAMES = Object.fromEntries(
  Object.entries(grpc.status).map(([name, code]) => [code, name]),
);

class RemoteEnvError extends Error {
  // `method` is the RPC that failed ('Make'); `serviceError` is grpc-js' error for it.
  constructor(method, serviceError) {
    const codeName = CODE_NAMES[serviceError.code] || `code ${serviceError.code}`;
    super(`${method} failed: ${codeName}: ${serviceError.details}`, { cause: serviceError });
    this.name = 'RemoteEnvError';
    this.method = method;
    // The numeric gRPC status code (grpc.status.*), e.g. 5 for NOT_FOUND.
    this.code = serviceError.code;
    this.codeName = codeName;
    // The server's message alone, the part a person acts on.
    this.details = serviceError.details;
  }
}

module.exports = { RemoteEnvError };
