#!/usr/bin/env node
'use strict';
// A random agent on Taxi-v3 over gRPC, in Node.js: the twin of examples/random_agent.py and
// examples/random_agent.cc. It makes the environment, resets it with a seed, steps random
// actions until the episode ends, renders it as text and closes it. Start a server first
// (scripts/run), install the client's packages once (npm ci in client_node/), then:
//
//   node client_node/random_agent.js [--target=127.0.0.1:50051] [--env=Taxi-v3] [--seed=42] \
//       [--token_file=FILE]
//
// The actions are drawn from Rng(seed), numpy's default_rng(seed) bit for bit, so the three
// agents play the same episode and print the same lines (for a Discrete observation).

const fs = require('node:fs');
const { parseArgs } = require('node:util');
const { RemoteEnv, RemoteEnvError } = require('./remote_env');
const { Rng } = require('./rng');
const { describe, sample } = require('./spaces');

const USAGE = 'usage: random_agent.js [--target=HOST:PORT] [--env=ID] [--seed=N] ' +
    '[--token_file=FILE]';

// The first token of a token file: blank lines and '#' lines skipped.
function readToken(path) {
  for (const line of fs.readFileSync(path, 'utf8').split('\n')) {
    const token = line.trim();
    if (token && !token.startsWith('#')) return token;
  }
  throw new Error(`the token file ${path} has no token`);
}

// A number as Python's f'{x:g}' writes it (6 significant digits), so the last line matches
// the Python agent's.
function formatG(x) {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? 'nan' : (x > 0 ? 'inf' : '-inf');
  const [mantissa, exponentText] = x.toExponential(5).split('e');
  const exponent = Number(exponentText);
  const strip = (digits) => (digits.includes('.') ? digits.replace(/\.?0+$/, '') : digits);
  if (exponent < -4 || exponent >= 6) {
    const sign = exponent < 0 ? '-' : '+';
    return `${strip(mantissa)}e${sign}${String(Math.abs(exponent)).padStart(2, '0')}`;
  }
  return strip(x.toFixed(5 - exponent));
}

// An observation as text: a scalar as itself, a tensor as its values.
function formatObservation(observation) {
  if (observation !== null && typeof observation === 'object') {
    return `[${Array.from(observation.data).join(' ')}]`;
  }
  return String(observation);
}

// Plays one episode of random actions and prints what happens.
async function play(target, envId, seed, token) {
  const env = await RemoteEnv.make(target, envId, { renderMode: 'ansi', token });
  try {
    console.log(`${envId}: observations ${describe(env.observationSpace)}, ` +
                `actions ${describe(env.actionSpace)}`);
    const reset = await env.reset({ seed });
    console.log(`reset(seed=${seed}) -> ${formatObservation(reset.observation)}`);
    process.stdout.write(await env.render());

    const rng = new Rng(seed);
    let episodeReturn = 0;
    let steps = 0;
    let step;
    do {
      step = await env.step(sample(env.actionSpace, rng));
      episodeReturn += step.reward;
      steps += 1;
    } while (!step.terminated && !step.truncated);
    process.stdout.write(await env.render());
    const ending = step.terminated ? 'terminated' : 'truncated';
    console.log(`episode ended after ${steps} steps (${ending}), return ${formatG(episodeReturn)}`);
  } catch (error) {
    // The first failure is the one to report, not a failed close after it.
    await env.close().catch(() => {});
    throw error;
  }
  await env.close();
}

// Parses the flags, plays an episode, and turns RPC errors into exit code 1.
async function main() {
  let values;
  try {
    ({ values } = parseArgs({
      options: {
        target: { type: 'string', default: '127.0.0.1:50051' },
        env: { type: 'string', default: 'Taxi-v3' },
        seed: { type: 'string', default: '42' },
        token_file: { type: 'string' },
      },
    }));
  } catch (error) {
    console.error(`${error.message}\n${USAGE}`);
    return 2;
  }
  if (!/^\d+$/.test(values.seed) || BigInt(values.seed) >= 2n ** 64n) {
    console.error(`--seed must be an integer in [0, 2^64), got ${values.seed}\n${USAGE}`);
    return 2;
  }
  const seed = BigInt(values.seed);
  const token = values.token_file ? readToken(values.token_file) : undefined;
  try {
    await play(values.target, values.env, seed, token);
  } catch (error) {
    if (!(error instanceof RemoteEnvError)) throw error;
    console.error(`${values.env} on ${values.target} failed: ${error.codeName}: ${error.details}`);
    return 1;
  }
  return 0;
}

if (require.main === module) {
  main().then((code) => { process.exitCode = code; });
}

module.exports = { formatG, play };
