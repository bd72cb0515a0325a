#!/usr/bin/env python3
"""With gymnasium importable, the Python client builds on Gymnasium's own classes.

gymnasium is not installed here, so a small fake `gymnasium` package (Env, spaces.Discrete /
Box / MultiDiscrete, vector.VectorEnv / AutoresetMode, envs.registration.EnvSpec, with
Gymnasium's constructor signatures) is written to a temporary directory and put first on the
path of a child interpreter, which imports gymrpc and reports what it built against the real
server. Without the fake, the same process must fall back to gymrpc's own classes. Run by CTest
with PYTHONPATH set to the built package and GYMRPC_SERVER to the server binary. (The real
Gymnasium, where a machine has it, is python_anchors_test.py's.)
"""

import importlib.util
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import textwrap
import unittest

import numpy as np

import gymnasium_reference as reference
from taxi_interop_test import ServerProcess, path_from_env

CHILD_TIMEOUT_SECONDS = 60

FAKE_GYMNASIUM = {
    "__init__.py": '''
        """A stand-in for gymnasium with the parts gymrpc builds on."""
        from gymnasium import spaces, vector

        FAKE = True


        class Env:
            metadata = {"render_modes": []}
            render_mode = None
            spec = None

            def reset(self, *, seed=None, options=None):
                # Records that a subclass's reset called Gymnasium's (which seeds np_random).
                self.seeded_with = seed

            def close(self):
                pass

            @property
            def unwrapped(self):
                return self
        ''',
    "spaces.py": '''
        import numpy as np


        class Discrete:
            def __init__(self, n, seed=None, start=0):
                self.n, self.start = np.int64(n), np.int64(start)
                self.shape, self.dtype = (), np.dtype(np.int64)


        class Box:
            def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
                self.dtype = np.dtype(dtype)
                self.low = np.asarray(low, dtype=self.dtype)
                self.high = np.asarray(high, dtype=self.dtype)
                self.shape = tuple(shape) if shape is not None else self.low.shape


        class MultiDiscrete:
            def __init__(self, nvec, dtype=np.int64, seed=None, start=None):
                self.dtype = np.dtype(dtype)
                self.nvec = np.array(nvec, dtype=self.dtype)
                self.start = (np.zeros_like(self.nvec) if start is None
                              else np.array(start, dtype=self.dtype))
                self.shape = self.nvec.shape
        ''',
    "envs/__init__.py": '''
        ''',
    "envs/registration.py": '''
        import dataclasses


        @dataclasses.dataclass
        class EnvSpec:
            id: str
            entry_point: object = None
            reward_threshold: object = None
            nondeterministic: bool = False
            max_episode_steps: object = None
            order_enforce: bool = True
            disable_env_checker: bool = False
            kwargs: dict = dataclasses.field(default_factory=dict)
            additional_wrappers: tuple = ()
            vector_entry_point: object = None
        ''',
    "vector/__init__.py": '''
        import enum


        class AutoresetMode(enum.Enum):
            NEXT_STEP = "NextStep"
            SAME_STEP = "SameStep"
            DISABLED = "Disabled"


        class VectorEnv:
            metadata = {}
            closed = False
            spec = None
            render_mode = None

            def reset(self, *, seed=None, options=None):
                self.seeded_with = seed
        ''',
}

# Runs in the child: builds environments and reports, as JSON, what they are made of.
CHILD = '''
import json
import sys

import numpy as np

import gymnasium
import gymrpc

target = sys.argv[1]
facts = {"GYMNASIUM": gymrpc.GYMNASIUM, "fake": getattr(gymnasium, "FAKE", False),
         "spaces_module": gymrpc.compat.spaces.__name__}

with gymrpc.make("Taxi-v3", target) as taxi:
    facts["taxi_is_env"] = isinstance(taxi, gymnasium.Env)
    facts["taxi_spaces"] = [type(taxi.observation_space).__module__ + "." +
                            type(taxi.observation_space).__name__, int(taxi.observation_space.n),
                            int(taxi.action_space.n)]
    observation, _ = taxi.reset(seed=5)
    facts["taxi_reset"] = [int(observation), taxi.seeded_with]
    spec = taxi.spec
    facts["taxi_spec"] = [type(spec).__module__ + "." + type(spec).__name__, spec.id,
                          spec.entry_point, spec.max_episode_steps, spec.kwargs]
    facts["taxi_step"] = int(taxi.step(np.int32(1))[0])

with gymrpc.make("CartPole-v1", target) as cart_pole:
    box = cart_pole.observation_space
    facts["cart_pole_box"] = [type(box).__module__ + "." + type(box).__name__, list(box.shape),
                              str(box.dtype), str(box.low.dtype), float(box.low[0])]
    cart_pole.reset(seed=0)
    facts["cart_pole_step"] = list(cart_pole.step(1)[0].shape)

with gymrpc.make_vec("Taxi-v3", 2, target,
                     autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP) as envs:
    facts["vector_is_env"] = isinstance(envs, gymnasium.vector.VectorEnv)
    batched = envs.observation_space
    facts["vector_spaces"] = [type(batched).__module__ + "." + type(batched).__name__,
                              batched.nvec.tolist(), type(envs.single_action_space).__name__]
    facts["vector_mode"] = envs.metadata["autoreset_mode"] is (
        gymnasium.vector.AutoresetMode.SAME_STEP)
    observations, _ = envs.reset(seed=5)
    facts["vector_reset"] = [observations.tolist()[0], envs.seeded_with]
    facts["vector_step"] = list(envs.step(np.array([1, 2]))[0].shape)
print(json.dumps(facts))
'''


class GymnasiumTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(path_from_env("GYMRPC_SERVER"))

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def run_child(self, directory):
        """Runs CHILD with the fake gymnasium first on its path; returns its facts."""
        package = pathlib.Path(directory) / "gymnasium"
        for name, source in FAKE_GYMNASIUM.items():
            path = package / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(textwrap.dedent(source).lstrip())
        environment = dict(os.environ)
        environment["PYTHONPATH"] = os.pathsep.join(
            [directory, environment.get("PYTHONPATH", "")])
        result = subprocess.run([sys.executable, "-c", CHILD, self.server.target],
                                capture_output=True, text=True, env=environment,
                                timeout=CHILD_TIMEOUT_SECONDS, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_with_gymnasium_the_client_uses_its_env_and_spaces(self):
        with tempfile.TemporaryDirectory() as directory:
            facts = self.run_child(directory)
        self.assertTrue(facts["fake"], "the child imported another gymnasium")
        self.assertTrue(facts["GYMNASIUM"])
        self.assertEqual(facts["spaces_module"], "gymnasium.spaces")
        self.assertTrue(facts["taxi_is_env"])
        self.assertEqual(facts["taxi_spaces"], ["gymnasium.spaces.Discrete", 500, 6])
        # Gymnasium's reset was called with the seed (to seed np_random), and the episode
        # is the server's: Taxi's start state for seed 5.
        self.assertEqual(facts["taxi_reset"], [reference.Taxi().reset(5)[0], 5])
        # Gymnasium's own EnvSpec, from which gymnasium.make makes the environment again.
        self.assertEqual(facts["taxi_spec"], [
            "gymnasium.envs.registration.EnvSpec", "gymrpc/Taxi-v3",
            "gymrpc.registration:make_registered", 200,
            {"env_id": "Taxi-v3", "target": self.server.target}])
        taxi = reference.Taxi()
        taxi.reset(5)
        self.assertEqual(facts["taxi_step"], taxi.step(1)[0])
        self.assertEqual(facts["cart_pole_box"],
                         ["gymnasium.spaces.Box", [4], "float32", "float32",
                          float(np.float32(-4.8))])
        self.assertEqual(facts["cart_pole_step"], [4])
        self.assertTrue(facts["vector_is_env"])
        self.assertEqual(facts["vector_spaces"],
                         ["gymnasium.spaces.MultiDiscrete", [500, 500], "Discrete"])
        self.assertTrue(facts["vector_mode"])
        self.assertEqual(facts["vector_reset"], [facts["taxi_reset"][0], 5])
        self.assertEqual(facts["vector_step"], [2])

    @unittest.skipIf(importlib.util.find_spec("gymnasium") is not None,
                     "gymnasium is installed, so there is no fallback to check")
    def test_without_gymnasium_the_client_uses_its_own_classes(self):
        import gymrpc
        from gymrpc import base, spaces
        self.assertFalse(gymrpc.GYMNASIUM)
        self.assertIs(gymrpc.compat.spaces, spaces)
        self.assertTrue(issubclass(gymrpc.RemoteEnv, base.Env))
        self.assertTrue(issubclass(gymrpc.RemoteVectorEnv, base.VectorEnv))
        with gymrpc.make("Taxi-v3", self.server.target) as env:
            self.assertIs(type(env.observation_space), spaces.Discrete)


if __name__ == "__main__":
    unittest.main()
