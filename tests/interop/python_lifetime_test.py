#!/usr/bin/env python3
"""Environments closed when their Python client goes away, however it goes.

Against the real gymrpc-server (idle timeout at its default of 600 s, so nothing here is the idle
reaper's doing): a client killed with SIGKILL has its environments freed by its lease within
moments; a script that exits or raises without close() closes them at exit; an environment
dropped is closed by the garbage collector; a forked child uses the parent's environment through
its own channel and leaves it open when it exits. (AsyncVectorEnv's forked workers are
python_anchors_test.py's.) Run by CTest with PYTHONPATH set to the built
package and GYMRPC_SERVER to the server binary.
"""

import atexit
import gc
import os
import subprocess
import sys
import textwrap
import time
import unittest

import grpc

import gymrpc
from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc
from python_client_test import start_server

# How long the server may take to see a dead client's connection: generous, since a loaded
# machine is slow; in practice it is milliseconds. Not a timing assertion: only an upper bound
# far below the idle timeout.
PATIENCE_SECONDS = 30
CHILD_TIMEOUT_SECONDS = 60


class LifetimeTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.server = start_server("--max_envs=3")
        cls.target = cls.server.target
        cls.channel = grpc.insecure_channel(cls.target)
        cls.stub = env_service_pb2_grpc.EnvServiceStub(cls.channel)

    @classmethod
    def tearDownClass(cls):
        cls.channel.close()
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def alive(self, handle):
        """Whether the server still holds the environment of `handle`."""
        try:
            self.stub.Reset(env_service_pb2.ResetRequest(handle=handle), timeout=10)
            return True
        except grpc.RpcError as error:
            self.assertEqual(error.code(), grpc.StatusCode.NOT_FOUND, error.details())
            return False

    def wait_until_gone(self, handles):
        deadline = time.monotonic() + PATIENCE_SECONDS
        while any(self.alive(handle) for handle in handles) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertEqual([self.alive(handle) for handle in handles], [False] * len(handles))

    def child(self, source):
        """Starts a Python child running `source` with the target as argv[1]."""
        return subprocess.Popen([sys.executable, "-c", textwrap.dedent(source), self.target],
                                stdout=subprocess.PIPE, text=True)

    def test_a_killed_client_frees_its_environments(self):
        client = self.child("""
            import sys, time
            import gymrpc
            taxi = gymrpc.make("Taxi-v3", sys.argv[1])
            copies = gymrpc.make_vec("CartPole-v1", 2, sys.argv[1])
            print(taxi.handle, copies.handle, flush=True)
            time.sleep(600)
            """)
        try:
            handles = client.stdout.readline().split()
            self.assertEqual(len(handles), 2)
            # --max_envs=3, and the client holds all three.
            with self.assertRaises(gymrpc.ResourceExhaustedError):
                gymrpc.make("Taxi-v3", self.target)
        finally:
            client.kill()  # SIGKILL: no close, no exit handler, nothing but the OS's cleanup
            client.wait(timeout=CHILD_TIMEOUT_SECONDS)
            client.stdout.close()
        self.wait_until_gone(handles)
        with gymrpc.make("Taxi-v3", self.target) as taxi:
            self.assertIsInstance(taxi.reset(seed=0)[0], int)

    def test_exiting_or_raising_without_close_closes_the_environments(self):
        # lease=False: closed by the client at exit, not by the server's end of the lease.
        for ending in ("pass", "raise KeyboardInterrupt"):
            with self.subTest(ending=ending):
                client = self.child(f"""
                    import sys
                    import gymrpc
                    env = gymrpc.make("Taxi-v3", sys.argv[1], lease=False)
                    env.reset(seed=0)
                    print(env.handle, flush=True)
                    {ending}
                    """)
                handle = client.stdout.readline().strip()
                client.wait(timeout=CHILD_TIMEOUT_SECONDS)
                client.stdout.close()
                self.assertTrue(handle)
                self.assertFalse(self.alive(handle))

    def test_garbage_collection_closes_a_dropped_environment(self):
        env = gymrpc.make("Taxi-v3", self.target, lease=False)
        handle = env.handle
        self.assertTrue(self.alive(handle))
        del env
        gc.collect()
        self.assertFalse(self.alive(handle))

    def test_a_forked_child_uses_its_own_channel_and_leaves_the_parents_environment(self):
        # Unary and without a lease, the parent has no gRPC call open when it forks, which
        # gRPC needs (a lease or a stream is a call open all the time: docs/clients.md).
        env = gymrpc.make("Taxi-v3", self.target, streaming=False, lease=False)
        self.addCleanup(env.close)
        first, _ = env.reset(seed=5)
        pid = os.fork()
        if pid == 0:
            # The child: steps the parent's environment through a channel of its own, then runs
            # the interpreter's exit handlers (which close a process's own environments), and
            # must leave the parent's open.
            code = 1
            try:
                observation, _, _, _, _ = env.step(1)
                code = 0 if isinstance(observation, int) else 2
                atexit._run_exitfuncs()
            finally:
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        self.assertEqual(os.waitstatus_to_exitcode(status), 0)
        self.assertTrue(self.alive(env.handle))
        self.assertIsInstance(env.reset(seed=5)[0], int)
        self.assertEqual(env.reset(seed=5)[0], first)


if __name__ == "__main__":
    unittest.main()
