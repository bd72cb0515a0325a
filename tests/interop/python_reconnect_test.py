#!/usr/bin/env python3
"""The Python client across a server restart: calls to a server that went away fail at once
with UnavailableError (not at their deadline), reconnect() makes the environment (or the
copies) again on the restarted server, gives up with DeadlineExceededError when no server
comes back, and frees the old environment of a server that never went away. Run by CTest
(tests/interop/CMakeLists.txt) with PYTHONPATH set to the built package.
"""

import socket
import unittest

import numpy as np

import gymrpc
from gymrpc.v1 import env_service_pb2
from taxi_interop_test import ServerProcess, path_from_env


def free_port():
    """A port the kernel just gave out and took back, for a server started twice on it."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class ReconnectTest(unittest.TestCase):
    def setUp(self):
        self.port = free_port()
        self.server = self.start()

    def tearDown(self):
        if self.server is not None:
            self.assertEqual(self.server.stop(), 0)

    def start(self):
        # The later --port overrides the --port=0 ServerProcess passes first.
        return ServerProcess(path_from_env("GYMRPC_SERVER"), [f"--port={self.port}"])

    def crash(self):
        """Kills the server as a crash would (SIGKILL: no drain)."""
        self.server._process.kill()
        self.server._process.wait()
        self.server._process.stdout.close()
        self.server = None

    def test_an_environment_is_made_again_on_the_restarted_server(self):
        env = gymrpc.make("Taxi-v3", self.server.target, timeout=60)
        env.reset(seed=3)
        old_handle = env.handle
        self.crash()
        with self.assertRaises(gymrpc.UnavailableError):  # At once, not after 60 s.
            env.step(0)
        self.server = self.start()
        env.reconnect(timeout=30)
        self.assertNotEqual(env.handle, old_handle)
        with self.assertRaises(gymrpc.FailedPreconditionError):  # A new environment: reset.
            env.step(0)
        with gymrpc.make("Taxi-v3", self.server.target) as fresh:
            self.assertEqual(env.reset(seed=5)[0], fresh.reset(seed=5)[0])
            self.assertEqual(env.step(1)[:4], fresh.step(1)[:4])
        env.close()

    def test_vector_copies_are_made_again(self):
        envs = gymrpc.make_vec("CartPole-v1", 3, self.server.target)
        envs.reset(seed=0)
        self.crash()
        with self.assertRaises(gymrpc.UnavailableError):
            envs.step(np.zeros(3, dtype=np.int64))
        self.server = self.start()
        envs.reconnect(timeout=30)
        observations, _ = envs.reset(seed=7)
        self.assertEqual(observations.shape, (3, 4))
        with gymrpc.make_vec("CartPole-v1", 3, self.server.target) as fresh:
            np.testing.assert_array_equal(observations, fresh.reset(seed=7)[0])
        envs.close()

    def test_reconnect_gives_up_when_no_server_comes_back(self):
        env = gymrpc.make("Taxi-v3", self.server.target)
        self.crash()
        with self.assertRaises(gymrpc.DeadlineExceededError) as raised:
            env.reconnect(timeout=1.5)
        self.assertIn("did not answer within 1.5 s", str(raised.exception))
        self.assertIn("UNAVAILABLE", str(raised.exception))
        env.close()  # With no server to tell: closed here, reaped there by the idle timeout.
        self.assertTrue(env.closed)

    def test_a_server_that_stayed_frees_the_old_environment(self):
        env = gymrpc.make("Taxi-v3", self.server.target)
        old_handle = env.handle
        env.reconnect(timeout=10)
        self.assertNotEqual(env.handle, old_handle)
        with self.assertRaises(gymrpc.NotFoundError):
            env.connection.call("Reset", env_service_pb2.ResetRequest(handle=old_handle))
        env.reset(seed=1)
        env.close()


if __name__ == "__main__":
    unittest.main()
