'use strict';
// The Node.js client against the real gymrpc-server: a seeded Taxi-v3 episode played through
// RemoteEnv, the error codes, deadlines and tokens, and random_agent.js as a user runs it,
// episode for episode the same as examples/random_agent.py. Run by CTest
// (client_node/CMakeLists.txt), which sets GYMRPC_SERVER to the server binary, NODE_PATH to the
// packages npm installed, and, when Debian's Python is there, GYMRPC_PYTHON, GYMRPC_PY_EXAMPLE
// and PYTHONPATH for the Python agent.

const assert = require('node:assert/strict');
const { execFile } = require('node:child_process');
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { after, before, describe, it } = require('node:test');
const grpc = require('@grpc/grpc-js');
const { formatG } = require('../random_agent');
const { RemoteEnv, RemoteEnvError } = require('../remote_env');
const { Rng } = require('../rng');
const { contains, sample } = require('../spaces');
const { ServerProcess, pathFromEnv } = require('./server_process');

const AGENT = path.join(__dirname, '..', 'random_agent.js');
const AGENT_TIMEOUT_MS = 60_000;
const TAXI_STATES = 500;
const TAXI_MAX_STEPS = 200;
// Every reward a Taxi-v3 step can give: a move, a correct drop-off, an illegal pick-up or
// drop-off.
const TAXI_REWARDS = [-1, 20, -10];
const TAXI_ACTION_NAMES = ['South', 'North', 'East', 'West', 'Pickup', 'Dropoff'];
const TOKEN = 'node-client-test-token-0123456789';

// Gymnasium's first Taxi-v3 observation for reset(seed=seed), computed as
// gymnasium/envs/toy_text/taxi.py does, independently of the server: categorical_sample of the
// uniform initial_state_distrib (the 300 states with the passenger at a stand other than the
// destination) on default_rng(seed), i.e. the first state whose cumulative probability
// exceeds one random() draw.
function gymnasiumResetObservation(seed) {
  const distribution = new Array(TAXI_STATES).fill(0);
  for (let row = 0; row < 5; ++row) {
    for (let col = 0; col < 5; ++col) {
      for (let passenger = 0; passenger < 4; ++passenger) {
        for (let destination = 0; destination < 4; ++destination) {
          if (passenger !== destination) {
            distribution[((row * 5 + col) * 5 + passenger) * 4 + destination] = 1;
          }
        }
      }
    }
  }
  const total = distribution.reduce((sum, count) => sum + count, 0);
  const draw = new Rng(seed).random();
  let cumulative = 0;
  for (let state = 0; state < TAXI_STATES; ++state) {
    cumulative += distribution[state] / total;  // np.cumsum adds in order, as here.
    if (cumulative > draw) return state;
  }
  throw new Error(`no state for the draw ${draw}`);
}

// Asserts that `promise` rejects with a RemoteEnvError of gRPC code `code` whose message (the
// part a person reads) contains `fragment`.
async function assertRpcError(promise, code, fragment) {
  await assert.rejects(promise, (error) => {
    assert.ok(error instanceof RemoteEnvError, `not a RemoteEnvError: ${error}`);
    assert.equal(error.code, code, error.message);
    assert.equal(error.codeName, Object.keys(grpc.status).find((k) => grpc.status[k] === code));
    assert.ok(error.details.includes(fragment), `"${fragment}" not in: ${error.details}`);
    return true;
  });
}

// Runs a program, bounded; resolves to { code, stdout, stderr } whatever its exit code.
function run(file, args, env = process.env) {
  return new Promise((resolve, reject) => {
    execFile(file, args, { env, timeout: AGENT_TIMEOUT_MS }, (error, stdout, stderr) => {
      if (error && typeof error.code !== 'number') reject(error);
      else resolve({ code: error ? error.code : 0, stdout, stderr });
    });
  });
}

describe('the Node.js client against gymrpc-server', { timeout: 240_000 }, () => {
  let server;
  let target;

  before(async () => {
    server = await ServerProcess.start(pathFromEnv('GYMRPC_SERVER'));
    target = server.target;
  });

  after(() => {
    if (server) server.kill();
  });

  it('plays a seeded Taxi-v3 episode to its end, every transition valid', async () => {
    const seed = 42;
    const env = await RemoteEnv.make(target, 'Taxi-v3', { renderMode: 'ansi' });
    assert.equal(env.observationSpace.discrete.n, String(TAXI_STATES));
    assert.equal(env.actionSpace.discrete.n, '6');
    assert.equal(env.spec.max_episode_steps, TAXI_MAX_STEPS);
    // The spec's kwargs and reset options arrive alike, as lists of KwargSpec messages.
    assert.deepEqual(env.spec.kwargs.map((kwarg) => kwarg.name), ['is_rainy', 'fickle_passenger']);
    assert.equal(env.spec.kwargs[0].type, 'KWARG_TYPE_BOOL');
    assert.ok(Array.isArray(env.spec.reset_options));
    // A list's size limits, published with it (int64s: decimal strings).
    const grid = await RemoteEnv.make(target, 'GridWorld-v0');
    const map = grid.spec.kwargs.find((kwarg) => kwarg.name === 'map');
    assert.equal(map.max_items, '100');
    assert.equal(map.max_string_bytes, '100');
    await grid.close();

    const reset = await env.reset({ seed });
    assert.equal(reset.observation, gymnasiumResetObservation(seed));
    assert.equal(reset.info.prob, 1);
    assert.equal(reset.info.action_mask.length, 6);

    const rng = new Rng(seed);
    let steps = 0;
    let step;
    let action;
    do {
      action = sample(env.actionSpace, rng);
      assert.ok(contains(env.actionSpace, action), `action ${action}`);
      step = await env.step(action);
      steps += 1;
      assert.ok(Number.isInteger(step.observation), `observation ${step.observation}`);
      assert.ok(contains(env.observationSpace, step.observation), `${step.observation}`);
      assert.ok(TAXI_REWARDS.includes(step.reward), `reward ${step.reward}`);
      // Only a drop-off at the destination terminates, and it pays 20.
      assert.equal(step.terminated, step.reward === 20, `step ${steps}`);
      assert.equal(step.info.prob, 1);
    } while (!step.terminated && !step.truncated && steps <= TAXI_MAX_STEPS);
    assert.ok(step.terminated || step.truncated);
    // The time limit truncates at exactly 200 steps, and only there.
    assert.ok(steps <= TAXI_MAX_STEPS, `${steps} steps`);
    assert.equal(step.truncated, !step.terminated && steps === TAXI_MAX_STEPS);

    const frame = await env.render();
    assert.ok(frame.startsWith('+---------+\n'), frame);
    assert.equal(frame.trimEnd().split('\n').at(-1).trim(), `(${TAXI_ACTION_NAMES[action]})`);
    // The episode is over: another step is refused until a reset.
    await assertRpcError(env.step(0), grpc.status.FAILED_PRECONDITION, 'Reset');
    await env.close();
    await env.close();  // A second close does nothing.
  });

  it('resets where Gymnasium does for seeds 0 to 9', async () => {
    const env = await RemoteEnv.make(target, 'Taxi-v3');
    try {
      for (let seed = 0; seed < 10; ++seed) {
        const { observation } = await env.reset({ seed: BigInt(seed) });
        assert.equal(observation, gymnasiumResetObservation(seed), `seed ${seed}`);
      }
    } finally {
      await env.close();
    }
  });

  it('gets NOT_FOUND (5) for an unknown environment id, naming the known one', async () => {
    await assertRpcError(RemoteEnv.make(target, 'Taxi-v2'), 5, 'Taxi-v3');
  });

  it('sends kwargs: an unknown one is INVALID_ARGUMENT (3) naming it', async () => {
    await assertRpcError(RemoteEnv.make(target, 'Taxi-v3', { kwargs: { is_windy: true } }), 3,
                         'is_windy');
    const rainy = await RemoteEnv.make(target, 'Taxi-v3', { kwargs: { is_rainy: true } });
    await rainy.close();
  });

  it('gets INVALID_ARGUMENT (3) for an action outside Discrete(6), which changes nothing',
     async () => {
       const env = await RemoteEnv.make(target, 'Taxi-v3');
       const twin = await RemoteEnv.make(target, 'Taxi-v3');
       try {
         await env.reset({ seed: 0 });
         await twin.reset({ seed: 0 });
         await assertRpcError(env.step(6), 3, 'Discrete(6)');
         await assertRpcError(env.step(-1), 3, 'Discrete(6)');
         // The refused environment steps on as its twin, never refused, does.
         for (const action of [0, 1, 2, 3]) {
           assert.deepEqual(await env.step(action), await twin.step(action));
         }
       } finally {
         await env.close();
         await twin.close();
       }
     });

  it('fails a call at its deadline with DEADLINE_EXCEEDED (4)', async () => {
    // A stopped server accepts the connection (the kernel does) but never answers.
    server.child.kill('SIGSTOP');
    try {
      await assertRpcError(RemoteEnv.make(target, 'Taxi-v3', { timeoutMs: 300 }), 4, 'Deadline');
    } finally {
      server.child.kill('SIGCONT');
    }
    // Resumed, the server answers again.
    const env = await RemoteEnv.make(target, 'Taxi-v3');
    await env.close();
  });

  it('plays with random_agent.js exactly the episode of examples/random_agent.py', async (t) => {
    const seed = '7';
    const node = await run(process.execPath, [AGENT, `--target=${target}`, `--seed=${seed}`]);
    assert.equal(node.code, 0, node.stderr);
    const lines = node.stdout.split('\n');
    assert.equal(lines[0], 'Taxi-v3: observations Discrete(500), actions Discrete(6)');
    assert.equal(lines[1], `reset(seed=${seed}) -> ${gymnasiumResetObservation(Number(seed))}`);
    assert.match(node.stdout,
                 /^episode ended after \d+ steps \((terminated|truncated)\), return -?\d+$/m);

    if (!process.env.GYMRPC_PYTHON) {
      t.skip('GYMRPC_PYTHON is not set: no Python agent to compare with');
      return;
    }
    const python = await run(pathFromEnv('GYMRPC_PYTHON'),
                             [pathFromEnv('GYMRPC_PY_EXAMPLE'), `--target=${target}`,
                              `--seed=${seed}`]);
    assert.equal(python.code, 0, python.stderr);
    // The same reset, frames, step count and return: the same episode.
    assert.equal(node.stdout, python.stdout);
  });

  it('reports a failed call as the Python agent does, with exit code 1', async () => {
    const agent = await run(process.execPath, [AGENT, `--target=${target}`, '--env=Taxi-v2']);
    assert.equal(agent.code, 1);
    assert.match(agent.stderr, new RegExp(`^Taxi-v2 on ${target} failed: NOT_FOUND: .*Taxi-v3`));
  });

  it('formats the return as Python\'s {:g} does', () => {
    const cases = [[-830, '-830'], [20, '20'], [0, '0'], [-1234.5678, '-1234.57'],
                   [1e6, '1e+06'], [123456, '123456'], [1.5e-5, '1.5e-05'], [0.0001, '0.0001']];
    for (const [value, text] of cases) assert.equal(formatG(value), text, `${value}`);
  });

  it('exits 0 on SIGTERM', async () => {
    const exit = await server.stop();
    assert.deepEqual(exit, { code: 0, signal: null });
  });
});

describe('a server with tokens', { timeout: 120_000 }, () => {
  let server;
  let directory;
  let tokenFile;

  before(async () => {
    directory = fs.mkdtempSync(path.join(os.tmpdir(), 'gymrpc-node-'));
    tokenFile = path.join(directory, 'tokens');
    fs.writeFileSync(tokenFile, `# the test's token\n${TOKEN}\n`);
    server = await ServerProcess.start(pathFromEnv('GYMRPC_SERVER'),
                                       [`--auth_token_file=${tokenFile}`]);
  });

  after(() => {
    if (server) server.kill();
    if (directory) fs.rmSync(directory, { recursive: true, force: true });
  });

  it('answers calls that carry the bearer token, and only those', async () => {
    await assertRpcError(RemoteEnv.make(server.target, 'Taxi-v3'), grpc.status.UNAUTHENTICATED,
                         'authorization');
    await assertRpcError(RemoteEnv.make(server.target, 'Taxi-v3', { token: 'x'.repeat(20) }),
                         grpc.status.UNAUTHENTICATED, "not one of this server's");
    const env = await RemoteEnv.make(server.target, 'Taxi-v3', { token: TOKEN });
    await env.reset({ seed: 1 });
    await env.step(0);
    await env.close();
  });

  it('lets random_agent.js send the token of --token_file', async () => {
    const withToken = await run(process.execPath,
                                [AGENT, `--target=${server.target}`, `--token_file=${tokenFile}`]);
    assert.equal(withToken.code, 0, withToken.stderr);
    const without = await run(process.execPath, [AGENT, `--target=${server.target}`]);
    assert.equal(without.code, 1);
    assert.match(without.stderr, /failed: UNAUTHENTICATED: /);
  });

  it('exits 0 on SIGTERM', async () => {
    assert.deepEqual(await server.stop(), { code: 0, signal: null });
  });
});
