#!/usr/bin/env python3
"""The Python client's transports, Gymnasium's semantics and what travels between processes.

Against the real gymrpc-server: the Session stream (the default) and unary calls give the same
episodes; a stream's answer has a deadline too; seeds, np_random, time limits, clipping; errors
that pickle with their code, environments that refuse to with a reason, Connections that pickle
as their settings. Run by CTest with PYTHONPATH set to the built package and GYMRPC_SERVER to the
server binary.
"""

import os
import pathlib
import pickle
import signal
import time
import unittest

import grpc
import numpy as np

import gymrpc
import gymnasium_reference as reference
from python_client_test import ServerTestCase


def stop_process(pid):
    """SIGSTOPs `pid` and waits until every thread of it is stopped: kill() returns before a
    thread running on another core has stopped, and that thread could still answer a call."""
    os.kill(pid, signal.SIGSTOP)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        states = [(task / "stat").read_text().rsplit(")", 1)[1].split()[0]
                  for task in pathlib.Path(f"/proc/{pid}/task").iterdir()]
        if all(state in "tT" for state in states):
            return
        time.sleep(0.001)
    raise AssertionError(f"process {pid} did not stop within 10 s")


class TransportTest(ServerTestCase):

    def test_streamed_and_unary_episodes_are_the_same(self):
        for env_id in ("Taxi-v3", "CartPole-v1", "Pendulum-v1"):
            with self.subTest(env_id=env_id):
                streamed = self.make(env_id)
                unary = self.make(env_id, streaming=False)
                self.assertTrue(streamed.streaming)
                self.assertFalse(unary.streaming)
                for seed in (0, 7):
                    first = [streamed.reset(seed=seed), unary.reset(seed=seed)]
                    np.testing.assert_array_equal(first[0][0], first[1][0])
                    unary.action_space.seed(seed)
                    for _ in range(30):
                        action = unary.action_space.sample()
                        a, b = streamed.step(action), unary.step(action)
                        np.testing.assert_array_equal(a[0], b[0])
                        self.assertEqual(a[1:4], b[1:4])
                        if a[2] or a[3]:
                            break

    def test_a_refused_request_on_the_stream_fails_alone(self):
        env = self.make()
        self.assert_error(gymrpc.FailedPreconditionError, grpc.StatusCode.FAILED_PRECONDITION,
                          ["Step on Taxi-v3", "Reset"], env.step, 0)
        self.assertEqual(env.reset(seed=3)[0], reference.Taxi().reset(3)[0])
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["Step on Taxi-v3"], env.step, 9)
        taxi = reference.Taxi()
        taxi.reset(3)
        self.assertEqual(env.step(1)[0], taxi.step(1)[0])

    def test_a_stream_answer_has_the_connections_deadline(self):
        server = gymrpc.Connection(self.target, timeout=0.5)
        env = gymrpc.make("Taxi-v3", server)
        env.reset(seed=0)
        stop_process(self.server.pid)
        try:
            self.assert_error(gymrpc.DeadlineExceededError, grpc.StatusCode.DEADLINE_EXCEEDED,
                              ["Step on Taxi-v3", "in time"], env.step, 0)
        finally:
            os.kill(self.server.pid, signal.SIGCONT)
        # The stream was given up; the next request opens another.
        env.reset(seed=0)
        self.assertIsInstance(env.step(0)[0], int)
        env.close()
        server.close()


class GymnasiumSemanticsTest(ServerTestCase):

    def test_np_random_is_seeded_with_the_environments_seed(self):
        env = self.make("CartPole-v1")
        env.reset(seed=11)
        self.assertEqual(env.np_random_seed, 11)
        self.assertEqual(env.np_random.bit_generator.state,
                         np.random.default_rng(11).bit_generator.state)
        # The first reset without a seed picks one, the server's and np_random's alike, so that
        # the episode can be played again.
        fresh = self.make("CartPole-v1")
        observation, _ = fresh.reset()
        seed = fresh.np_random_seed
        self.assertTrue(0 <= seed < 2**64)
        np.testing.assert_array_equal(observation, reference.CartPole().reset(seed))
        # Later resets without a seed go on with the generator, as Gymnasium's do.
        self.assertFalse(np.array_equal(fresh.reset()[0], observation))
        self.assertEqual(fresh.np_random_seed, seed)

    def test_seeds_are_the_wires_64_bits(self):
        env = self.make()
        self.assertEqual(env.reset(seed=2**64 - 1)[0], reference.Taxi().reset(2**64 - 1)[0])
        with self.assertRaises(ValueError) as caught:
            env.reset(seed=2**64)
        self.assertIn("2**64", str(caught.exception))
        with self.assertRaises(ValueError):
            env.reset(seed=-1)

    def test_max_episode_steps_minus_one_lifts_the_time_limit(self):
        env = self.make(max_episode_steps=-1)
        env.reset(seed=0)
        for _ in range(250):  # Taxi's limit is 200; South at the edge never ends an episode
            _, _, terminated, truncated, _ = env.step(0)
            self.assertFalse(terminated or truncated)
        with self.assertRaises(ValueError):
            self.make(max_episode_steps=0)

    def test_out_of_bounds_actions_are_refused_or_clipped_as_asked(self):
        refusing = self.make("Pendulum-v1")
        refusing.reset(seed=0)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["Step on Pendulum-v1"], refusing.step, np.array([5.0], np.float32))
        clipping = self.make("Pendulum-v1", clip_actions=True)
        bound = self.make("Pendulum-v1")
        for env in (clipping, bound):
            env.reset(seed=4)
        for torque in (5.0, -7.5, 1.25):
            a = clipping.step(np.array([torque]))
            b = bound.step(np.clip(np.array([torque], np.float32), -2.0, 2.0))
            np.testing.assert_array_equal(a[0], b[0])
            self.assertEqual(a[1], b[1])
        # NaN is not a number to clip: still refused.
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT, [],
                          clipping.step, np.array([np.nan], np.float32))


class PicklingTest(ServerTestCase):

    def test_errors_pickle_with_their_code_details_and_message(self):
        env = self.make()
        env.reset(seed=0)
        with self.assertRaises(gymrpc.InvalidArgumentError) as caught:
            env.step(6)
        error = caught.exception
        copy = pickle.loads(pickle.dumps(error))
        self.assertIs(type(copy), gymrpc.InvalidArgumentError)
        self.assertEqual((copy.code, copy.details, str(copy)),
                         (error.code, error.details, str(error)))
        # Gymnasium's AsyncVectorEnv re-raises a worker's error as type(error)(error).
        again = type(copy)(copy)
        self.assertEqual((type(again), again.code, again.details, str(again)),
                         (type(error), error.code, error.details, str(error)))
        # A message alone takes the class's code.
        self.assertEqual(gymrpc.InvalidArgumentError("no").code, grpc.StatusCode.INVALID_ARGUMENT)
        for cls, code in ((gymrpc.Error, grpc.StatusCode.INTERNAL),
                          (gymrpc.NotFoundError, grpc.StatusCode.NOT_FOUND),
                          (gymrpc.UnavailableError, grpc.StatusCode.UNAVAILABLE)):
            made = pickle.loads(pickle.dumps(cls(code, "details")))
            self.assertEqual((type(made), made.code, made.details, str(made)),
                             (cls, code, "details", f"{code.name}: details"))

    def test_environments_refuse_to_pickle_and_say_what_to_pass_instead(self):
        env = self.make()
        vector_env = gymrpc.make_vec("Taxi-v3", 2, self.target)
        self.addCleanup(vector_env.close)
        for remote, advice in ((env, "lambda: gymrpc.make"),
                               (vector_env, "a function that makes one")):
            with self.assertRaises(TypeError) as caught:
                pickle.dumps(remote)
            self.assertIn(advice, str(caught.exception))
            self.assertIn(self.target, str(caught.exception))

    def test_a_connection_pickles_as_its_settings(self):
        connection = gymrpc.Connection(self.target, timeout=3, token="some-token-0123456789")
        copy = pickle.loads(pickle.dumps(connection))
        self.assertIsNot(copy, connection)
        self.assertEqual((copy.target, copy.timeout, copy.metadata),
                         (connection.target, 3.0, connection.metadata))
        plain = pickle.loads(pickle.dumps(gymrpc.Connection(self.target)))
        with gymrpc.make("Taxi-v3", plain) as env:
            self.assertEqual(env.reset(seed=1)[0], reference.Taxi().reset(1)[0])
        plain.close()


if __name__ == "__main__":
    unittest.main()
