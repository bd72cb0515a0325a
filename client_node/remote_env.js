'use strict';
// RemoteEnv: one gymrpc environment with Gymnasium's API, for Node.js. Every method returns a
// Promise; a failed call rejects with a RemoteEnvError that keeps the server's gRPC code and
// message.
//
//   const { RemoteEnv } = require('./remote_env');
//   const env = await RemoteEnv.make('127.0.0.1:50051', 'Taxi-v3', { renderMode: 'ansi' });
//   const { observation, info } = await env.reset({ seed: 42 });
//   const { reward, terminated, truncated } = await env.step(1);  // also observation, info
//   console.log(await env.render());
//   await env.close();

const grpc = require('@grpc/grpc-js');
const { envService } = require('./proto');
const { RemoteEnvError } = require('./remote_env_error');
const { actionTensor } = require('./spaces');
const { fromStruct, toStruct } = require('./struct');
const { fromTensor } = require('./tensor');

// Every call has a deadline, so a stuck server or network fails the call instead of hanging.
const DEFAULT_TIMEOUT_MS = 10_000;

class RemoteEnv {
  // Use RemoteEnv.make.
  constructor(client, made, callOptions) {
    this.client = client;
    this.callOptions = callOptions;
    // The opaque handle naming the environment on the server.
    this.handle = made.handle;
    // gymrpc.v1.EnvSpec: id, spaces, max_episode_steps, render_modes, and the KwargSpec lists
    // kwargs (what make accepts) and reset_options (what reset accepts), each with its type,
    // default_value, choices, min and max, and its size limits max_items (lists) and
    // max_string_bytes (strings; int64s, so decimal strings here), ...
    this.spec = made.spec;
    this.observationSpace = made.spec.observation_space;
    this.actionSpace = made.spec.action_space;
    this.closed = false;
  }

  // gymnasium.make(envId, render_mode=..., max_episode_steps=..., **kwargs) on the server at
  // `target` (host:port). Options:
  //   renderMode       'ansi' or 'rgb_array' (one of the spec's render modes), or none
  //   kwargs           the environment's keyword arguments, a plain object
  //   maxEpisodeSteps  overrides the spec's time limit
  //   timeoutMs        the deadline of each call, from its start (10 s by default)
  //   token            sent as `authorization: Bearer <token>` with every call (for a server
  //                    started with --auth_token_file)
  //   credentials      grpc.ChannelCredentials (e.g. grpc.credentials.createSsl(ca)) for a TLS
  //                    server; plaintext by default
  static async make(target, envId, options = {}) {
    const metadata = new grpc.Metadata();
    if (options.token) metadata.set('authorization', `Bearer ${options.token}`);
    const callOptions = { metadata, timeoutMs: options.timeoutMs ?? DEFAULT_TIMEOUT_MS };
    const Client = envService();
    const client = new Client(target, options.credentials ?? grpc.credentials.createInsecure());
    const request = {
      env_id: envId,
      kwargs: toStruct(options.kwargs),
      render_mode: options.renderMode ?? '',
    };
    if (options.maxEpisodeSteps !== undefined) request.max_episode_steps = options.maxEpisodeSteps;
    try {
      const made = await unaryCall(client, 'Make', request, callOptions);
      return new RemoteEnv(client, made, callOptions);
    } catch (error) {
      closeChannel(client);
      throw error;
    }
  }

  // env.reset(seed=..., options=...) -> { observation, info }. `seed` (a number or BigInt in
  // [0, 2^64)) reseeds the environment; without it the environment's generator goes on.
  async reset({ seed, options } = {}) {
    const request = { handle: this.handle, options: toStruct(options) };
    if (seed !== undefined) {
      const valid = typeof seed === 'bigint' || Number.isSafeInteger(seed);
      if (!valid || BigInt(seed) < 0n || BigInt(seed) >= 2n ** 64n) {
        throw new RangeError(`a seed is an integer in [0, 2^64); got ${seed}`);
      }
      request.seed = BigInt(seed).toString();
    }
    const reset = await this.call('Reset', request);
    return { observation: fromTensor(reset.observation), info: fromStruct(reset.info) };
  }

  // env.step(action) -> { observation, reward, terminated, truncated, info }. `action` is an
  // element of the action space: a number for Discrete, an array for MultiDiscrete, an array
  // (or { data }) of the Box's shape, row-major; or a ready gymrpc.v1.Tensor message.
  async step(action) {
    const request = { handle: this.handle, action: actionTensor(this.actionSpace, action) };
    const step = await this.call('Step', request);
    return {
      observation: fromTensor(step.observation),
      reward: step.reward,
      terminated: step.terminated,
      truncated: step.truncated,
      info: fromStruct(step.info),
    };
  }

  // env.render(): the ansi text (a string), or the rgb_array image as { dtype: 'uint8',
  // shape: [height, width, 3], data }.
  async render() {
    const rendered = await this.call('Render', { handle: this.handle });
    return rendered.frame === 'ansi' ? rendered.ansi : fromTensor(rendered.rgb_array);
  }

  // env.close(): closes the environment on the server, then the channel. Closing twice does
  // nothing the second time.
  async close() {
    if (this.closed) return;
    this.closed = true;
    try {
      await this.call('Close', { handle: this.handle });
    } finally {
      closeChannel(this.client);
    }
  }

  call(method, request) {
    return unaryCall(this.client, method, request, this.callOptions);
  }
}

// Closes a client's channel. (Not client.close(): grpc-js also names each RPC in lower camel
// case, so on an EnvService client close() is the Close RPC.)
function closeChannel(client) {
  grpc.getClientChannel(client).close();
}

// One unary call with its deadline and metadata, as a Promise.
function unaryCall(client, method, request, { metadata, timeoutMs }) {
  return new Promise((resolve, reject) => {
    const deadline = new Date(Date.now() + timeoutMs);
    // A copy each call: grpc-js may add to the metadata it sends.
    client[method](request, metadata.clone(), { deadline }, (error, response) => {
      if (error) reject(new RemoteEnvError(method, error));
      else resolve(response);
    });
  });
}

module.exports = { RemoteEnv, RemoteEnvError, DEFAULT_TIMEOUT_MS };
