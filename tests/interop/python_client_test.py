#!/usr/bin/env python3
"""The Python client (client_python/gymrpc) against the real gymrpc-server.

Gymnasium's API over the wire: what reset, step and render return and in which
types, trajectories equal to Gymnasium's (its Taxi, CartPole and Pendulum
rewritten in numpy, gymnasium_reference.py), errors that keep the server's
status code and message, closing, tokens, TLS and a Unix-domain socket. Run by CTest
(tests/interop/CMakeLists.txt), which sets PYTHONPATH to the built package and
GYMRPC_SERVER to the server binary.
"""

import os
import shutil
import socket
import subprocess
import tempfile
import unittest

import grpc
import numpy as np

import gymrpc
from gymrpc import compat
from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc
import gymnasium_reference as reference
from taxi_interop_test import ServerProcess, path_from_env

TOKENS = ("interop-python-client-0123456789", "interop-python-other-9876543210")


def start_server(*flags):
    return ServerProcess(path_from_env("GYMRPC_SERVER"), flags)


class ServerTestCase(unittest.TestCase):
    """One server for the class's tests; each test closes what it makes."""

    @classmethod
    def setUpClass(cls):
        cls.server = start_server()
        cls.target = cls.server.target

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def make(self, env_id="Taxi-v3", **kwargs):
        env = gymrpc.make(env_id, self.target, **kwargs)
        self.addCleanup(env.close)
        return env

    def raw_stub(self, metadata=()):
        """The generated stub, to look at the server's side of what the client did."""
        channel = grpc.insecure_channel(self.target)
        self.addCleanup(channel.close)
        stub = env_service_pb2_grpc.EnvServiceStub(channel)
        return lambda method, request: getattr(stub, method)(
            request, timeout=10, metadata=metadata)

    def assert_error(self, error_class, code, fragments, call, *args, **kwargs):
        """Asserts that call(*args, **kwargs) raises error_class with `code`, and that its
        message contains every fragment. Returns the exception."""
        with self.assertRaises(error_class) as caught:
            call(*args, **kwargs)
        error = caught.exception
        self.assertIsInstance(error, gymrpc.Error)
        self.assertEqual(error.code, code, str(error))
        for fragment in fragments:
            self.assertIn(fragment, str(error))
        return error


class RemoteEnvTest(ServerTestCase):

    def test_make_describes_the_environment_as_gymnasium_does(self):
        env = self.make(render_mode="ansi")
        self.assertIsInstance(env, compat.Env)
        self.assertEqual(str(env), "<RemoteEnv<Taxi-v3>>")
        self.assertIsInstance(env.observation_space, compat.spaces.Discrete)
        self.assertEqual(env.observation_space.n, 500)
        self.assertEqual(env.observation_space.start, 0)
        self.assertEqual(env.action_space.n, 6)
        self.assertEqual(env.metadata["render_modes"], ["ansi", "rgb_array"])
        self.assertEqual(env.metadata["render_fps"], 4)
        self.assertEqual(env.render_mode, "ansi")
        self.assertIs(env.unwrapped, env)
        # Without gymnasium the spec is the server's description, as remote_spec always is.
        self.assertIs(env.spec, env.remote_spec)
        spec = env.remote_spec
        self.assertEqual((spec.id, spec.max_episode_steps, spec.reward_threshold),
                         ("Taxi-v3", 200, 8.0))
        self.assertEqual(spec.render_modes, ("ansi", "rgb_array"))
        self.assertTrue(spec.has_transition_model)
        self.assertEqual([kwarg.name for kwarg in spec.accepted_kwargs],
                         ["is_rainy", "fickle_passenger"])
        self.assertEqual(spec.accepted_kwargs[0].type, "bool")
        self.assertIs(spec.accepted_kwargs[0].default, False)
        listed = next(listed for listed in self.raw_stub()("ListEnvs",
                                                           env_service_pb2.ListEnvsRequest()).envs
                      if listed.id == "Taxi-v3")
        self.assertEqual([option.name for option in spec.accepted_reset_options],
                         [option.name for option in listed.reset_options])
        self.assertTrue(env.handle)

    def test_reset_and_step_return_gymnasiums_tuples_and_types(self):
        env = self.make()
        reset = env.reset(seed=42)
        self.assertIsInstance(reset, tuple)
        self.assertEqual(len(reset), 2)
        observation, info = reset
        # A Python int, as Gymnasium's toy-text environments return (Taxi's `int(s)`).
        self.assertIs(type(observation), int)
        self.assertIn(observation, env.observation_space)
        self.assertEqual(observation, reference.Taxi().reset(42)[0])
        self.assertEqual(info["prob"], 1.0)
        self.assertEqual(info["action_mask"].dtype, np.int8)
        self.assertEqual(info["action_mask"].shape, (6,))

        step = env.step(env.action_space.sample())
        self.assertIsInstance(step, tuple)
        self.assertEqual(len(step), 5)
        observation, reward, terminated, truncated, info = step
        self.assertIs(type(observation), int)
        self.assertIn(observation, env.observation_space)
        self.assertIsInstance(reward, float)
        self.assertIs(type(terminated), bool)
        self.assertIs(type(truncated), bool)
        self.assertIsInstance(info, dict)
        # Every integer form of an action is taken.
        for action in (1, np.int64(1), np.int32(1), np.uint8(1), np.array(1)):
            with self.subTest(action=repr(action)):
                self.assertIn(env.step(action)[0], env.observation_space)

    def test_seeded_taxi_trajectories_equal_gymnasiums(self):
        env = self.make()
        for seed in (0, 7, 42):
            taxi = reference.Taxi()
            self.assertEqual(env.reset(seed=seed)[0], taxi.reset(seed)[0])
            actions = np.random.default_rng(1000 + seed)
            steps = 0
            # Three episodes: the later ones are reset without a seed, so the
            # environment's generator must go on as Gymnasium's does.
            for episode in range(3):
                if episode:
                    observation, info = env.reset()
                    expected, expected_info = taxi.reset()
                    self.assertEqual(observation, expected, (seed, episode))
                    np.testing.assert_array_equal(info["action_mask"],
                                                  expected_info["action_mask"])
                done = False
                while not done:
                    action = int(actions.integers(6))
                    got = env.step(action)
                    expected = taxi.step(action)
                    steps += 1
                    self.assertEqual(got[:4], expected[:4], (seed, episode, steps))
                    np.testing.assert_array_equal(got[4]["action_mask"],
                                                  expected[4]["action_mask"])
                    done = got[2] or got[3]
            self.assertGreater(steps, 3)

    def test_time_limit_override_truncates(self):
        env = self.make(max_episode_steps=5)
        self.assertEqual(env.spec.max_episode_steps, 5)
        env.reset(seed=0)
        flags = [env.step(1)[2:4] for _ in range(5)]
        self.assertEqual(flags, [(False, False)] * 4 + [(False, True)])
        self.assert_error(gymrpc.FailedPreconditionError,
                          grpc.StatusCode.FAILED_PRECONDITION, ["Reset"], env.step, 1)

    def test_cart_pole_observations_are_float32_boxes_on_gymnasiums_trajectory(self):
        env = self.make("CartPole-v1")
        space = env.observation_space
        self.assertIsInstance(space, compat.spaces.Box)
        self.assertEqual((space.shape, space.dtype), ((4,), np.float32))
        self.assertEqual(space.low[0], np.float32(-4.8))
        # Gymnasium 1.x's bounds: none on the velocities.
        self.assertEqual(space.high[3], np.inf)
        self.assertEqual(space.low[1], -np.inf)
        cart_pole = reference.CartPole()
        observation, info = env.reset(seed=3)
        self.assertEqual((observation.dtype, observation.shape), (np.float32, (4,)))
        np.testing.assert_array_equal(observation, cart_pole.reset(3))
        self.assertEqual(info, {})
        actions = np.random.default_rng(5)
        for step in range(500):
            action = int(actions.integers(2))
            observation, reward, terminated, truncated, _ = env.step(action)
            expected, expected_reward, expected_terminated = cart_pole.step(action)
            self.assertEqual((observation.dtype, observation.shape), (np.float32, (4,)))
            np.testing.assert_allclose(observation, expected, rtol=1e-6, atol=1e-7)
            self.assertEqual((reward, terminated), (expected_reward, expected_terminated))
            if terminated or truncated:
                break
        self.assertTrue(terminated, "a random CartPole episode ends by failing")
        self.assertGreater(step, 5)

    def test_pendulum_takes_box_actions_and_follows_gymnasium(self):
        env = self.make("Pendulum-v1")
        space = env.action_space
        self.assertIsInstance(space, compat.spaces.Box)
        self.assertEqual((space.shape, space.dtype), ((1,), np.float32))
        np.testing.assert_array_equal((space.low, space.high), ([-2.0], [2.0]))
        pendulum = reference.Pendulum()
        np.testing.assert_array_equal(env.reset(seed=5)[0], pendulum.reset(5))
        # float32 (the space's dtype), float64, a list and integers all go.
        torques = [np.array([1.5], np.float32), np.array([-2.0]), [0.5], np.array([1]),
                   space.sample()]
        for torque in torques:
            with self.subTest(torque=repr(torque)):
                observation, reward, terminated, truncated, _ = env.step(torque)
                expected, expected_reward = pendulum.step(np.asarray(torque, np.float64))
                np.testing.assert_allclose(observation, expected, rtol=1e-6, atol=1e-7)
                self.assertAlmostEqual(reward, expected_reward, places=9)
                self.assertEqual((terminated, truncated), (False, False))
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["Box(-2, 2, (1,), float32)", "[-2, 2]"], env.step,
                          np.array([2.5], np.float32))
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["shape (2,)"], env.step, np.zeros(2, np.float32))
        # The refused actions changed nothing: the next step is still Gymnasium's.
        observation = env.step(np.array([0.0], np.float32))[0]
        np.testing.assert_allclose(observation, pendulum.step(np.array([0.0]))[0],
                                   rtol=1e-6, atol=1e-7)

    def test_render_returns_text_an_rgb_image_or_none(self):
        taxi = self.make(render_mode="ansi")
        taxi.reset(seed=1)
        frame = taxi.render()
        self.assertIsInstance(frame, str)
        self.assertTrue(frame.startswith("+---------+\n"), frame)

        cart_pole = self.make("CartPole-v1", render_mode="rgb_array")
        cart_pole.reset(seed=1)
        image = cart_pole.render()
        self.assertIsInstance(image, np.ndarray)
        self.assertEqual((image.dtype, image.shape), (np.uint8, (400, 600, 3)))
        self.assertTrue(image.flags.writeable)
        self.assertGreater(len(np.unique(image.reshape(-1, 3), axis=0)), 2)
        for _ in range(5):
            cart_pole.step(1)
        self.assertFalse(np.array_equal(cart_pole.render(), image),
                         "the cart moved, so the frame changes")

        taxi_image = self.make(render_mode="rgb_array")
        taxi_image.reset(seed=0)
        self.assertEqual((taxi_image.render().dtype, taxi_image.render().shape),
                         (np.uint8, (350, 550, 3)))  # Gymnasium's Taxi frame

        self.assertIsNone(self.make().render())
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["human", "rgb_array"], gymrpc.make, "Taxi-v3", self.target,
                          render_mode="human")

    def test_errors_keep_the_code_and_the_servers_message(self):
        error = self.assert_error(gymrpc.NotFoundError, grpc.StatusCode.NOT_FOUND,
                                  ["Make('Taxi-v2')", self.target, "NOT_FOUND", "Taxi-v3"],
                                  gymrpc.make, "Taxi-v2", self.target)
        self.assertIn("Taxi-v3", error.details)
        self.assertNotIn(self.target, error.details)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["is_windy", "is_rainy"], gymrpc.make, "Taxi-v3", self.target,
                          is_windy=True)
        env = self.make()
        self.assert_error(gymrpc.FailedPreconditionError, grpc.StatusCode.FAILED_PRECONDITION,
                          ["Step on Taxi-v3", "Reset"], env.step, 0)
        env.reset(seed=0)
        twin = self.make()
        twin.reset(seed=0)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["Discrete(6)"], env.step, 6)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["float64"], env.step, 1.0)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["Discrete(6)"], env.step, -1)
        # A refused action changes nothing: the environment goes on as its twin.
        for action in (0, 1, 2, 3):
            self.assertEqual(env.step(action)[:4], twin.step(action)[:4])

    def test_connection_errors_say_what_to_do(self):
        # A bound socket that never listens: connections to it are refused.
        with socket.socket() as unused:
            unused.bind(("127.0.0.1", 0))
            unreachable = f"127.0.0.1:{unused.getsockname()[1]}"
            self.assert_error(gymrpc.UnavailableError, grpc.StatusCode.UNAVAILABLE,
                              [unreachable, "is a gymrpc-server listening"], gymrpc.make,
                              "Taxi-v3", unreachable, timeout=5)
        # A socket that listens but never speaks HTTP/2: the call waits for its deadline.
        with socket.socket() as silent:
            silent.bind(("127.0.0.1", 0))
            silent.listen()
            self.assert_error(gymrpc.DeadlineExceededError, grpc.StatusCode.DEADLINE_EXCEEDED,
                              ["within 0.5 s", "timeout="], gymrpc.make, "Taxi-v3",
                              f"127.0.0.1:{silent.getsockname()[1]}", timeout=0.5)

    def test_client_side_mistakes_are_python_errors(self):
        env = self.make()
        with self.assertRaises(ValueError):
            env.reset(seed=-1)
        with self.assertRaises(TypeError):
            env.reset(seed=1.5)
        with self.assertRaises(TypeError):
            env.step("North")
        with self.assertRaises(TypeError):
            env.reset(seed=0, options={"low": object()})
        with self.assertRaises(ValueError):
            gymrpc.make("Taxi-v3", self.target, timeout=0)

    def test_reset_options_travel_with_numpy_values(self):
        env = self.make("CartPole-v1")
        observation, _ = env.reset(seed=0, options={"low": np.float64(-0.001),
                                                    "high": np.float32(0.001)})
        self.assertTrue(np.all(np.abs(observation) <= 0.001), observation)
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["wobble"], env.reset, seed=0, options={"wobble": 1})

    def test_kwargs_go_to_the_environment(self):
        rainy = self.make(is_rainy=True)
        self.assertEqual(rainy.spec.kwargs, {"is_rainy": True})
        # PendulumCart-v0's `target` kwarg clashes with make's: env_kwargs takes it.
        cart = self.make("PendulumCart-v0", env_kwargs={"target": "fixed"}, mode="pid")
        self.assertEqual(cart.spec.kwargs, {"target": "fixed", "mode": "pid"})
        observation, _ = cart.reset(seed=0)
        self.assertEqual(observation.shape, (6,))
        self.assert_error(gymrpc.InvalidArgumentError, grpc.StatusCode.INVALID_ARGUMENT,
                          ["target"], gymrpc.make, "PendulumCart-v0", self.target,
                          env_kwargs={"target": "zigzag"})
        with self.assertRaises(ValueError):
            gymrpc.make("Taxi-v3", self.target, env_kwargs={"is_rainy": True}, is_rainy=True)

    def test_close_is_idempotent_and_frees_the_environment(self):
        stub = self.raw_stub()
        env = gymrpc.make("Taxi-v3", self.target)
        env.reset(seed=0)
        handle = env.handle
        env.close()
        env.close()
        self.assertTrue(env.closed)
        self.assert_error(gymrpc.FailedPreconditionError, grpc.StatusCode.FAILED_PRECONDITION,
                          ["closed"], env.step, 0)
        with self.assertRaises(grpc.RpcError) as caught:
            stub("Reset", env_service_pb2.ResetRequest(handle=handle))
        self.assertEqual(caught.exception.code(), grpc.StatusCode.NOT_FOUND)

        with gymrpc.make("Taxi-v3", self.target) as env:
            env.reset(seed=0)
            handle = env.handle
        self.assertTrue(env.closed)
        with self.assertRaises(grpc.RpcError) as caught:
            stub("Reset", env_service_pb2.ResetRequest(handle=handle))
        self.assertEqual(caught.exception.code(), grpc.StatusCode.NOT_FOUND)

    def test_environments_share_a_connection_that_outlives_them(self):
        with gymrpc.Connection(self.target) as connection:
            first = gymrpc.make("Taxi-v3", connection)
            second = gymrpc.make("CartPole-v1", connection)
            first.close()
            self.assertEqual(second.reset(seed=0)[0].shape, (4,))
            second.close()
            ids = [spec.id for spec in gymrpc.list_envs(connection)]
            self.assertIn("Taxi-v3", ids)
            with self.assertRaises(ValueError):
                gymrpc.make("Taxi-v3", connection, token=TOKENS[0])
        self.assertEqual(ids, sorted(ids))
        self.assertTrue({"CartPole-v1", "Pendulum-v1", "GridWorld-v0"} <= set(ids))

    def test_transition_model_is_gymnasiums_P(self):
        env = self.make()
        model = env.P
        self.assertEqual((len(model), len(model[0])), (500, 6))
        observation, _ = env.reset(seed=3)
        for action in (0, 2, 4, 1):
            outcomes = model[int(observation)][action]
            self.assertEqual(len(outcomes), 1)
            probability, next_state, reward, terminated = outcomes[0]
            observation, got_reward, got_terminated, _, _ = env.step(action)
            self.assertEqual((probability, next_state, reward, terminated),
                             (1.0, observation, got_reward, got_terminated))
        self.assert_error(gymrpc.FailedPreconditionError, grpc.StatusCode.FAILED_PRECONDITION,
                          [], lambda: self.make("CartPole-v1").P)


class TokenTest(unittest.TestCase):
    """A server started with --auth_token_file."""

    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        cls.token_file = os.path.join(cls.directory.name, "tokens")
        with open(cls.token_file, "w", encoding="utf-8") as tokens:
            tokens.write("# the trainers' tokens\n\n" + "\n".join(TOKENS) + "\n")
        cls.server = start_server(f"--auth_token_file={cls.token_file}")
        cls.target = cls.server.target

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        cls.directory.cleanup()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def test_read_token_file_skips_comments_and_blank_lines(self):
        self.assertEqual(gymrpc.read_token_file(self.token_file), TOKENS[0])
        empty = os.path.join(self.directory.name, "empty")
        with open(empty, "w", encoding="utf-8") as tokens:
            tokens.write("# no token yet\n")
        with self.assertRaises(ValueError):
            gymrpc.read_token_file(empty)

    def test_calls_need_one_of_the_servers_tokens(self):
        for token in (None, "not-one-of-the-servers-tokens"):
            with self.subTest(token=token):
                with self.assertRaises(gymrpc.UnauthenticatedError) as caught:
                    gymrpc.make("Taxi-v3", self.target, token=token)
                self.assertEqual(caught.exception.code, grpc.StatusCode.UNAUTHENTICATED)
                self.assertIn("token=", str(caught.exception))
                self.assertNotIn(TOKENS[0], str(caught.exception))
        with gymrpc.make("Taxi-v3", self.target, token=TOKENS[0],
                         render_mode="ansi") as env:
            self.assertEqual(env.reset(seed=0)[0], reference.Taxi().reset(0)[0])
            env.step(0)
            self.assertIn("+---------+", env.render())

    def test_an_environment_answers_only_the_token_that_made_it(self):
        with gymrpc.make("Taxi-v3", self.target, token=TOKENS[0]) as env:
            env.reset(seed=0)
            channel = grpc.insecure_channel(self.target)
            try:
                stub = env_service_pb2_grpc.EnvServiceStub(channel)
                with self.assertRaises(grpc.RpcError) as caught:
                    stub.Reset(env_service_pb2.ResetRequest(handle=env.handle), timeout=10,
                               metadata=(("authorization", f"Bearer {TOKENS[1]}"),))
            finally:
                channel.close()
            self.assertEqual(caught.exception.code(), grpc.StatusCode.PERMISSION_DENIED)
            self.assertIn(env.step(0)[0], env.observation_space)


@unittest.skipIf(shutil.which("openssl") is None, "openssl makes the test certificates")
class TlsTest(unittest.TestCase):
    """TLS and mutual TLS, with certificates made by openssl (as tls_test.cc makes them)."""

    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.TemporaryDirectory()
        key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
        cls.run_openssl("req", "-x509", *key, "-days", "2", "-subj", "/CN=gymrpc-test-ca",
                        "-keyout", cls.path("ca.key"), "-out", cls.path("ca.pem"))
        with open(cls.path("san.ext"), "w", encoding="utf-8") as extensions:
            extensions.write("subjectAltName=IP:127.0.0.1,DNS:localhost\n")
        for name, extra in (("server", ["-extfile", cls.path("san.ext")]), ("client", [])):
            cls.run_openssl("req", *key, "-subj", f"/CN={name}", "-keyout",
                            cls.path(f"{name}.key"), "-out", cls.path(f"{name}.csr"))
            cls.run_openssl("x509", "-req", "-days", "2", "-in", cls.path(f"{name}.csr"),
                            "-CA", cls.path("ca.pem"), "-CAkey", cls.path("ca.key"),
                            "-CAcreateserial", "-out", cls.path(f"{name}.pem"), *extra)

    @classmethod
    def tearDownClass(cls):
        cls.directory.cleanup()

    @classmethod
    def path(cls, name):
        return os.path.join(cls.directory.name, name)

    @classmethod
    def run_openssl(cls, *arguments):
        subprocess.run(["openssl", *arguments], check=True, capture_output=True, timeout=60)

    @classmethod
    def pem(cls, name):
        with open(cls.path(name), "rb") as pem:
            return pem.read()

    def start(self, *flags):
        server = start_server(f"--tls_cert_file={self.path('server.pem')}",
                              f"--tls_key_file={self.path('server.key')}", *flags)
        self.addCleanup(lambda: self.assertEqual(server.stop(), 0))
        return server.target

    def test_a_tls_server_answers_clients_that_trust_its_ca(self):
        target = self.start()
        with gymrpc.make("Taxi-v3", target, root_certificates=self.pem("ca.pem")) as env:
            self.assertEqual(env.reset(seed=0)[0], reference.Taxi().reset(0)[0])
        with self.assertRaises(gymrpc.UnavailableError):
            gymrpc.make("Taxi-v3", target, timeout=5)

    def test_a_mutual_tls_server_needs_the_clients_certificate(self):
        target = self.start(f"--tls_client_ca_file={self.path('ca.pem')}")
        with self.assertRaises(gymrpc.UnavailableError):
            gymrpc.make("Taxi-v3", target, root_certificates=self.pem("ca.pem"), timeout=5)
        with gymrpc.make("Taxi-v3", target, root_certificates=self.pem("ca.pem"),
                         certificate_chain=self.pem("client.pem"),
                         private_key=self.pem("client.key").decode()) as env:
            self.assertIn(env.reset(seed=0)[0], env.observation_space)
        with self.assertRaises(ValueError):
            gymrpc.make("Taxi-v3", target, root_certificates=self.pem("ca.pem"),
                        certificate_chain=self.pem("client.pem"))



class UnixSocketTest(unittest.TestCase):
    """The client over a Unix-domain socket of a server started with --listen=unix:PATH."""

    def test_a_seeded_taxi_episode_over_the_socket_is_gymnasiums(self):
        directory = tempfile.mkdtemp(prefix="gymrpc-python-")
        self.addCleanup(shutil.rmtree, directory, ignore_errors=True)
        target = "unix:" + os.path.join(directory, "gymrpc.sock")
        server = start_server(f"--listen={target}")
        self.addCleanup(server.stop)
        for streaming in (True, False):
            env = gymrpc.make("Taxi-v3", target, streaming=streaming)
            self.addCleanup(env.close)
            taxi = reference.Taxi()
            self.assertEqual(env.reset(seed=42)[0], taxi.reset(42)[0])
            self.assertEqual(env.step(1)[:4], taxi.step(1)[:4])


if __name__ == "__main__":
    unittest.main()
