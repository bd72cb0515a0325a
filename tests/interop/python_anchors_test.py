#!/usr/bin/env python3
"""The Python client held against the real Gymnasium 1.2.3 and Stable-Baselines3 2.7.1.

They are not dependencies of gymrpc: this test takes them from the anchors beside the repository
(<repo>/../shared/anchors/python, unmodified copies) and skips, saying so, on a machine without
them (SB3's part also needs Debian's python3-torch). Against the real gymrpc-server:

- gymnasium.utils.env_checker.check_env passes on every served id with no check skipped, with
  the warnings Gymnasium's own environment gets where Gymnasium has the id;
- gymrpc.register: gymnasium.make wraps as it wraps its own ids, make_vec, make(env.spec), a
  TimeLimit that extends past the server's;
- spaces that compare equal to Gymnasium's, Taxi episodes equal to Gymnasium's, and CartPole-v1
  (physics="gymnasium") equal to Gymnasium's own CartPole bit for bit over balanced 500-step
  episodes;
- AsyncVectorEnv and SubprocVecEnv with forked workers, and a worker's error reaching the parent
  with its class and code.

Run by CTest with PYTHONPATH set to the built package and GYMRPC_SERVER to the server binary.
"""

import importlib.util
import json
import os
import pathlib
import subprocess
import sys
import textwrap
import unittest
import warnings

REPO = pathlib.Path(__file__).resolve().parents[2]
ANCHORS = REPO.parent / "shared" / "anchors" / "python"
if (ANCHORS / "gymnasium").is_dir():
    # Before gymrpc is imported: it builds on gymnasium when it can import it.
    sys.path.insert(0, str(ANCHORS))

import numpy as np  # noqa: E402

try:
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env
except ImportError:
    gym = None

import gymrpc  # noqa: E402
from taxi_interop_test import ServerProcess, path_from_env  # noqa: E402

SKIP_REASON = (f"the anchors' Gymnasium is not at {ANCHORS} (a clone has no ../shared/anchors), "
               "nor is gymnasium installed")
HAS_TORCH = importlib.util.find_spec("torch") is not None
CHILD_TIMEOUT_SECONDS = 300

# Ids Gymnasium has too: check_env must warn about nothing it does not warn about on its own.
GYMNASIUM_IDS = ("CartPole-v1", "Pendulum-v1", "Taxi-v3")
# What check_env may say about gymrpc's own environments' spaces (unbounded or constant
# observation elements, unnormalised actions): a design of each environment, not the API.
SPACE_WARNINGS = ("infinity", "symmetric and normalized", "maximum and minimum values are equal")


def balance(observation):
    """Pushes towards where the pole falls, and back towards the middle: it holds the pole up
    for thousands of steps."""
    x, x_dot, theta, theta_dot = observation
    return 1 if 0.05 * x + 0.1 * x_dot + theta + 0.5 * theta_dot > 0 else 0


HAS_PYGAME = importlib.util.find_spec("pygame") is not None


def checker_warnings(env, skip_render_check=False):
    """check_env(env); the warnings it gave, as text."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=skip_render_check)
    return sorted({str(warning.message) for warning in caught})


def cart_pole_episodes_in_gymnasium(seeds):
    """Gymnasium's own CartPole-v1 played with `balance` from each seed, in a child interpreter
    whose numpy computes cos and sin with the C library: numpy's AVX-512 kernels (SVML), which
    it picks on CPUs that have them, differ from those by up to 3 ulp, so Gymnasium's own
    trajectories differ between such machines and others after a hundred balanced steps."""
    from numpy.core._multiarray_umath import __cpu_features__ as features
    environment = dict(os.environ)
    environment["PYTHONPATH"] = os.pathsep.join([str(ANCHORS), environment.get("PYTHONPATH", "")])
    if features.get("AVX512_SKX"):
        environment["NPY_DISABLE_CPU_FEATURES"] = "AVX512_SKX"
    source = textwrap.dedent(f"""
        import json, sys
        import gymnasium as gym
        def balance(o):
            return 1 if 0.05 * o[0] + 0.1 * o[1] + o[2] + 0.5 * o[3] > 0 else 0
        episodes = []
        env = gym.make("CartPole-v1")
        for seed in {list(seeds)!r}:
            o, _ = env.reset(seed=seed)
            steps = [o.tolist()]
            while True:
                o, r, terminated, truncated, _ = env.step(balance(o))
                steps.append(o.tolist() + [r, terminated, truncated])
                if terminated or truncated:
                    break
            episodes.append(steps)
        json.dump(episodes, sys.stdout)
        """)
    result = subprocess.run([sys.executable, "-c", source], capture_output=True, text=True,
                            env=environment, timeout=CHILD_TIMEOUT_SECONDS, check=True)
    return json.loads(result.stdout)


@unittest.skipIf(gym is None, SKIP_REASON)
class GymnasiumAnchorTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(path_from_env("GYMRPC_SERVER"))
        cls.target = cls.server.target
        cls.registered = gymrpc.register(cls.target)

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def make(self, env_id, **kwargs):
        env = gymrpc.make(env_id, self.target, **kwargs)
        self.addCleanup(env.close)
        return env

    def test_the_client_builds_on_the_real_gymnasium(self):
        self.assertTrue(gymrpc.GYMNASIUM)
        self.assertTrue(pathlib.Path(gym.__file__).is_relative_to(ANCHORS) or
                        not (ANCHORS / "gymnasium").is_dir())
        env = self.make("Taxi-v3")
        self.assertIsInstance(env, gym.Env)
        self.assertIs(type(env.spec), gym.envs.registration.EnvSpec)

    def test_check_env_passes_on_every_served_id_with_no_skips(self):
        ids = [spec.id for spec in gymrpc.list_envs(self.target)]
        self.assertEqual(len(ids), 7, ids)
        for env_id in ids:
            with self.subTest(env_id=env_id):
                remote = checker_warnings(self.make(env_id))
                registered = gym.make(f"gymrpc/{env_id}")
                self.addCleanup(registered.close)
                self.assertEqual(checker_warnings(registered.unwrapped), remote)
                if env_id in GYMNASIUM_IDS:
                    # Gymnasium's own environments draw with pygame, which Debian's Python may
                    # lack; gymrpc's draw on the server, so theirs are never skipped.
                    own = gym.make(env_id).unwrapped
                    self.assertEqual(remote, checker_warnings(own, not HAS_PYGAME))
                else:
                    for warning in remote:
                        self.assertTrue(any(part in warning for part in SPACE_WARNINGS),
                                        warning)

    def test_spaces_and_metadata_are_gymnasiums(self):
        for env_id in GYMNASIUM_IDS:
            with self.subTest(env_id=env_id):
                remote, own = self.make(env_id), gym.make(env_id).unwrapped
                self.assertEqual(remote.observation_space, own.observation_space)
                self.assertEqual(remote.action_space, own.action_space)
                self.assertEqual(remote.metadata["render_fps"], own.metadata["render_fps"])
                self.assertEqual(remote.spec.max_episode_steps,
                                 gym.spec(env_id).max_episode_steps)
                self.assertEqual(remote.spec.reward_threshold, gym.spec(env_id).reward_threshold)

    def test_registered_ids_make_vectorize_and_remake_as_gymnasiums_do(self):
        self.assertIn("gymrpc/CartPole-v1", self.registered)
        env = gym.make("gymrpc/CartPole-v1")
        self.addCleanup(env.close)
        own = gym.make("CartPole-v1")
        self.assertEqual([type(layer).__name__ for layer in _layers(env)][:-1],
                         [type(layer).__name__ for layer in _layers(own)][:-1])
        self.assertEqual(env.spec.max_episode_steps, 500)
        # The TimeLimit is Gymnasium's, so it extends past the server's 500.
        longer = gym.make("gymrpc/CartPole-v1", max_episode_steps=700, physics="gymnasium")
        self.addCleanup(longer.close)
        observation, _ = longer.reset(seed=0)
        for step in range(1, 701):
            observation, _, terminated, truncated, _ = longer.step(balance(observation))
            self.assertFalse(terminated)
            if truncated:
                break
        self.assertEqual(step, 700)
        # A spec makes the environment again, as gymnasium.make(spec) makes its own.
        made = self.make("Taxi-v3", is_rainy=True)
        again = gym.make(made.spec)
        self.addCleanup(again.close)
        self.assertEqual(again.unwrapped.remote_spec.kwargs, {"is_rainy": True})
        self.assertEqual(again.reset(seed=3)[0], made.reset(seed=3)[0])

        vector = gym.make_vec("gymrpc/CartPole-v1", num_envs=3)
        self.addCleanup(vector.close)
        self.assertIsInstance(vector, gymrpc.RemoteVectorEnv)
        sync = gym.make_vec("gymrpc/CartPole-v1", num_envs=3, vectorization_mode="sync")
        self.addCleanup(sync.close)
        own_vector = gym.make_vec("CartPole-v1", num_envs=3, vectorization_mode="sync")
        for seed in (0, [3, 1, 4]):
            expected = own_vector.reset(seed=seed)[0]
            np.testing.assert_array_equal(vector.reset(seed=seed)[0], expected)
            np.testing.assert_array_equal(sync.reset(seed=seed)[0], expected)
        with self.assertRaises(ValueError):
            gym.make_vec("gymrpc/Taxi-v3", num_envs=2, render_mode="rgb_array")
        frames = gym.make_vec("gymrpc/Taxi-v3", num_envs=2, vectorization_mode="sync",
                              render_mode="rgb_array")
        self.addCleanup(frames.close)
        frames.reset(seed=0)
        self.assertEqual([frame.shape for frame in frames.render()], [(350, 550, 3)] * 2)

    def test_taxi_episodes_are_gymnasiums(self):
        remote = self.make("Taxi-v3")
        own = gym.make("Taxi-v3")
        for seed in range(5):
            a, b = remote.reset(seed=seed), own.reset(seed=seed)
            self.assertEqual(a[0], b[0])
            self.assertIs(type(a[0]), type(b[0]))
            own.action_space.seed(seed)
            while True:
                action = own.action_space.sample()
                x, y = remote.step(action), own.step(action)
                # Rewards travel as doubles: -1.0 where Gymnasium's Taxi gives -1.
                self.assertEqual(x[:4], y[:4])
                self.assertEqual(x[4]["prob"], y[4]["prob"])
                np.testing.assert_array_equal(x[4]["action_mask"], y[4]["action_mask"])
                if x[2] or x[3]:
                    break

    def test_balanced_cart_pole_episodes_are_gymnasiums_bit_for_bit(self):
        seeds = range(5)
        expected = cart_pole_episodes_in_gymnasium(seeds)
        env = self.make("CartPole-v1", physics="gymnasium")
        for seed, episode in zip(seeds, expected):
            with self.subTest(seed=seed):
                observation, _ = env.reset(seed=seed)
                played = [observation.tolist()]
                while True:
                    observation, reward, terminated, truncated, _ = env.step(
                        balance(observation))
                    played.append(observation.tolist() + [reward, terminated, truncated])
                    if terminated or truncated:
                        break
                self.assertEqual(len(played), 501, "a whole balanced episode")
                self.assertEqual(played, episode)

    def test_async_vector_env_with_forked_workers(self):
        factory = _RemoteFactory(self.target)
        envs = gym.vector.AsyncVectorEnv([factory] * 3, context="fork")
        self.addCleanup(envs.close)
        reference = gym.vector.SyncVectorEnv([factory] * 3)
        self.addCleanup(reference.close)
        np.testing.assert_array_equal(envs.reset(seed=7)[0], reference.reset(seed=7)[0])
        for _ in range(30):
            actions = np.array([0, 1, 1])
            a, b = envs.step(actions), reference.step(actions)
            for x, y in zip(a[:4], b[:4]):
                np.testing.assert_array_equal(x, y)
        # A refused action in a worker reaches the parent as the same error.
        with self.assertRaises(gymrpc.InvalidArgumentError) as caught:
            envs.step(np.array([0, 7, 0]))
        self.assertEqual(caught.exception.code.name, "INVALID_ARGUMENT")
        self.assertIn("Step on CartPole-v1", str(caught.exception))

    @unittest.skipUnless(HAS_TORCH, "Stable-Baselines3 needs torch (Debian's python3-torch)")
    def test_stable_baselines3_subproc_vec_env_with_forked_workers(self):
        from stable_baselines3.common.env_checker import check_env as sb3_check_env
        from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
        factory = _RemoteFactory(self.target)
        sb3_check_env(factory())
        envs = SubprocVecEnv([factory] * 2, start_method="fork")
        self.addCleanup(envs.close)
        reference = DummyVecEnv([factory] * 2)
        self.addCleanup(reference.close)
        envs.seed(3)
        reference.seed(3)
        np.testing.assert_array_equal(envs.reset(), reference.reset())
        for _ in range(30):
            a, b = envs.step(np.array([1, 0])), reference.step(np.array([1, 0]))
            for x, y in zip(a[:3], b[:3]):
                np.testing.assert_array_equal(x, y)


class _RemoteFactory:
    """A picklable function making a remote CartPole-v1 (workers call it)."""

    def __init__(self, target):
        self.target = target

    def __call__(self):
        return gymrpc.make("CartPole-v1", self.target)


def _layers(env):
    """The wrappers of `env`, outermost first, then the environment."""
    layers = [env]
    while hasattr(layers[-1], "env"):
        layers.append(layers[-1].env)
    return layers


if __name__ == "__main__":
    unittest.main()
