'use strict';
// A gymrpc-server on a loopback port that the kernel picks, run as the C++ and Python tests run
// it: it prints one line, "gymrpc-server listening on HOST:PORT", once it serves, and SIGTERM
// makes it drain and exit 0.

const fs = require('node:fs');
const { spawn } = require('node:child_process');

const LISTENING_PREFIX = 'gymrpc-server listening on ';
// Bounds on starting (until the listening line) and on stopping.
const START_TIMEOUT_MS = 30_000;
const STOP_TIMEOUT_MS = 30_000;

// The file that environment variable `name` names; CTest sets it, and run by hand a missing one
// fails clearly.
function pathFromEnv(name) {
  const path = process.env[name];
  if (!path || !fs.existsSync(path)) {
    throw new Error(`set ${name} to an existing file (CTest sets it); got ${JSON.stringify(path)}`);
  }
  return path;
}

class ServerProcess {
  constructor(child, target) {
    this.child = child;
    // host:port, from the listening line.
    this.target = target;
    this.exited = new Promise((resolve) => {
      child.once('exit', (code, signal) => resolve({ code, signal }));
    });
  }

  // Starts the server with extra `flags` and waits, bounded, for its listening line.
  static async start(serverPath, flags = []) {
    // stderr (the server's log) is inherited, so CTest shows it when a test fails.
    const child = spawn(serverPath, ['--host=127.0.0.1', '--port=0', ...flags],
                        { stdio: ['ignore', 'pipe', 'inherit'] });
    const target = await new Promise((resolve, reject) => {
      let output = '';
      const fail = (message) => {
        clearTimeout(timer);
        child.kill('SIGKILL');
        reject(new Error(`${message}; it printed ${JSON.stringify(output)}`));
      };
      const timer = setTimeout(
          () => fail(`gymrpc-server did not report listening within ${START_TIMEOUT_MS} ms`),
          START_TIMEOUT_MS);
      const onExit = (code, signal) => {
        fail(`gymrpc-server exited before listening (code ${code}, signal ${signal})`);
      };
      child.once('exit', onExit);
      child.once('error', (error) => fail(`cannot run ${serverPath}: ${error.message}`));
      child.stdout.on('data', (chunk) => {
        output += chunk;
        const end = output.indexOf('\n');
        if (end < 0) return;
        child.removeListener('exit', onExit);
        const line = output.slice(0, end);
        if (!line.startsWith(LISTENING_PREFIX)) {
          fail('unexpected first line from gymrpc-server');
          return;
        }
        clearTimeout(timer);
        resolve(line.slice(LISTENING_PREFIX.length));
      });
    });
    // Anything more the server prints is read and dropped, so that it never blocks on a pipe.
    child.stdout.removeAllListeners('data');
    child.stdout.resume();
    return new ServerProcess(child, target);
  }

  // Sends SIGTERM and returns how the server exited, { code, signal }. A server that hangs is
  // killed, and then signal is 'SIGKILL'.
  async stop() {
    this.child.kill('SIGTERM');
    let timer;
    const timedOut = new Promise((resolve) => {
      timer = setTimeout(() => resolve(null), STOP_TIMEOUT_MS);
    });
    const exit = await Promise.race([this.exited, timedOut]);
    clearTimeout(timer);
    if (exit) return exit;
    this.child.kill('SIGKILL');
    return this.exited;
  }

  // Kills the server if it still runs (a test that failed before stopping it).
  kill() {
    if (this.child.exitCode === null && this.child.signalCode === null) this.child.kill('SIGKILL');
  }
}

module.exports = { ServerProcess, pathFromEnv };
