#!/usr/bin/env python3
"""RemoteVectorEnv, the Python client's Gymnasium VectorEnv, against the real gymrpc-server.

Batched spaces and arrays, each copy on Gymnasium's trajectory for its seed (seed + i) in every
autoreset mode, Gymnasium's batched infos with their masks (the same from packed infos as from
per-copy ones), masked resets, and closing. Run by CTest with PYTHONPATH set to the built
package and GYMRPC_SERVER to the server binary.
"""

import unittest

import grpc
import numpy as np

import gymrpc
from gymrpc import compat, tensors
from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc
import gymnasium_reference as reference
from taxi_interop_test import ServerProcess, path_from_env

NUM_ENVS = 3


class RemoteVectorEnvTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.server = ServerProcess(path_from_env("GYMRPC_SERVER"))
        cls.target = cls.server.target

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on SIGTERM")

    def make_vec(self, env_id="Taxi-v3", num_envs=NUM_ENVS, **kwargs):
        envs = gymrpc.make_vec(env_id, num_envs, self.target, **kwargs)
        self.addCleanup(envs.close)
        return envs

    def test_spaces_and_arrays_are_batched(self):
        envs = self.make_vec("CartPole-v1", 4)
        self.assertIsInstance(envs, compat.VectorEnv)
        self.assertEqual(repr(envs), "RemoteVectorEnv(CartPole-v1, num_envs=4)")
        self.assertEqual(envs.num_envs, 4)
        self.assertEqual(envs.single_observation_space.shape, (4,))
        self.assertIsInstance(envs.observation_space, compat.spaces.Box)
        self.assertEqual((envs.observation_space.shape, envs.observation_space.dtype),
                         ((4, 4), np.float32))
        self.assertIsInstance(envs.action_space, compat.spaces.MultiDiscrete)
        np.testing.assert_array_equal(envs.action_space.nvec, [2, 2, 2, 2])
        self.assertIs(envs.metadata["autoreset_mode"], compat.AutoresetMode.NEXT_STEP)
        observations, infos = envs.reset(seed=10)
        self.assertEqual((observations.dtype, observations.shape), (np.float32, (4, 4)))
        for index in range(4):
            np.testing.assert_array_equal(observations[index],
                                          reference.CartPole().reset(10 + index))
        self.assertEqual(infos, {})
        envs.action_space.seed(0)
        observations, rewards, terminations, truncations, infos = envs.step(
            envs.action_space.sample())
        self.assertEqual((observations.dtype, observations.shape), (np.float32, (4, 4)))
        self.assertEqual((rewards.dtype, rewards.shape), (np.float64, (4,)))
        self.assertEqual((terminations.dtype, truncations.dtype), (np.bool_, np.bool_))
        np.testing.assert_array_equal(rewards, np.ones(4))
        self.assertIsNone(envs.render())

    def run_copies(self, envs, seed, steps):
        """Steps `envs` with random actions, comparing each copy with Gymnasium's Taxi
        seeded seed + i, in `envs`' autoreset mode. Returns how many episodes ended."""
        taxis = [reference.Taxi() for _ in range(envs.num_envs)]
        observations, infos = envs.reset(seed=seed)
        self.assertEqual(observations.tolist(),
                         [taxi.reset(seed + index)[0] for index, taxi in enumerate(taxis)])
        self.assertEqual(infos["action_mask"].shape, (envs.num_envs, 6))
        ended = np.zeros(envs.num_envs, dtype=bool)
        endings = 0
        actions = np.random.default_rng(seed)
        mode = envs.metadata["autoreset_mode"]
        no_final = np.zeros(envs.num_envs, dtype=bool)
        for _ in range(steps):
            action = actions.integers(6, size=envs.num_envs)
            observations, rewards, terminations, truncations, infos = envs.step(action)
            for index, taxi in enumerate(taxis):
                if mode == compat.AutoresetMode.NEXT_STEP and ended[index]:
                    expected = (taxi.reset()[0], 0.0, False, False)
                else:
                    expected = taxi.step(int(action[index]))[:4]
                    if mode == compat.AutoresetMode.SAME_STEP and (expected[2] or expected[3]):
                        self.assertTrue(infos["_final_obs"][index])
                        self.assertEqual(infos["final_obs"][index], expected[0])
                        self.assertTrue(infos["_final_info"][index])
                        self.assertEqual(infos["final_info"]["prob"][index], 1.0)
                        expected = (taxi.reset()[0],) + expected[1:]
                    elif mode == compat.AutoresetMode.SAME_STEP:
                        self.assertFalse(infos.get("_final_obs", no_final)[index])
                got = (observations[index], rewards[index], terminations[index],
                       truncations[index])
                self.assertEqual(got, expected, (mode, index))
            ended = terminations | truncations
            endings += int(ended.sum())
        return endings

    def test_next_step_autoreset_follows_gymnasium(self):
        envs = self.make_vec()
        self.assertGreater(self.run_copies(envs, seed=20, steps=450), NUM_ENVS)

    def test_same_step_autoreset_keeps_the_final_observation(self):
        envs = self.make_vec(autoreset_mode="SameStep")
        self.assertIs(envs.metadata["autoreset_mode"], compat.AutoresetMode.SAME_STEP)
        self.assertGreater(self.run_copies(envs, seed=30, steps=450), NUM_ENVS)

    def test_disabled_autoreset_resets_the_copies_of_a_mask(self):
        envs = self.make_vec(autoreset_mode=gymrpc.AutoresetMode.DISABLED,
                             max_episode_steps=2)
        observations, _ = envs.reset(seed=0)
        envs.step(np.zeros(NUM_ENVS, dtype=np.int64))
        stepped, _, _, truncations, _ = envs.step(np.zeros(NUM_ENVS, dtype=np.int64))
        np.testing.assert_array_equal(truncations, [True] * NUM_ENVS)
        with self.assertRaises(gymrpc.FailedPreconditionError):
            envs.step(np.zeros(NUM_ENVS, dtype=np.int64))
        mask = np.array([False, True, False])
        observations, infos = envs.reset(seed=100, options={"reset_mask": mask})
        # Copy 1 is reset with seed 100 + 1; the others keep their last observation.
        self.assertEqual(observations.tolist(),
                         [stepped[0], reference.Taxi().reset(101)[0], stepped[2]])
        np.testing.assert_array_equal(infos["_prob"], mask)
        with self.assertRaises(ValueError):
            envs.reset(options={"reset_mask": [1, 0, 1]})

    def assert_same_infos(self, got, expected, path="infos"):
        self.assertEqual(sorted(got), sorted(expected), path)
        for key, value in expected.items():
            where = f"{path}[{key!r}]"
            if isinstance(value, dict):
                self.assert_same_infos(got[key], value, where)
                continue
            self.assertEqual((got[key].dtype, got[key].shape), (value.dtype, value.shape), where)
            if value.dtype == object:  # final observations, None where there is none
                for mine, theirs in zip(got[key], value):
                    self.assertIs(type(mine), type(theirs), where)
                    np.testing.assert_array_equal(np.asarray(mine, dtype=object),
                                                  np.asarray(theirs, dtype=object), where)
            else:
                np.testing.assert_array_equal(got[key], value, where)

    def test_packed_infos_batch_as_per_copy_infos_do(self):
        """The client asks for packed infos; batched, they are what the per-copy infos that a
        client not asking gets would give, masks and same-step final_obs / final_info too."""
        envs = self.make_vec(autoreset_mode="SameStep", max_episode_steps=5)
        self.assertTrue(envs._make_request.pack_infos)
        channel = grpc.insecure_channel(self.target)
        self.addCleanup(channel.close)
        stub = env_service_pb2_grpc.EnvServiceStub(channel)
        handle = stub.Make(env_service_pb2.MakeRequest(
            env_id="Taxi-v3", num_envs=NUM_ENVS, max_episode_steps=5,
            autoreset_mode=env_service_pb2.AUTORESET_MODE_SAME_STEP), timeout=10).handle
        self.addCleanup(stub.Close, env_service_pb2.CloseRequest(handle=handle), timeout=10)

        def reset(**options):
            mask = options.pop("reset_mask", None)
            _, infos = envs.reset(seed=7, options=None if mask is None else {"reset_mask": mask})
            per_copy = stub.VectorReset(env_service_pb2.VectorResetRequest(
                handle=handle, seed=7, reset_mask=[] if mask is None else mask.tolist()),
                timeout=10)
            self.assertEqual(len(per_copy.packed_infos), 0)
            self.assert_same_infos(infos, envs._batch_infos(per_copy))
            return infos

        infos = reset()
        self.assertEqual(infos["prob"].dtype, np.float64)
        self.assertEqual((infos["action_mask"].dtype, infos["action_mask"].shape),
                         (np.int8, (NUM_ENVS, 6)))
        actions = np.random.default_rng(0)
        finals = 0
        for step in range(12):
            if step == 2:
                # Copy 1 restarts, so its episodes end two steps after the others'.
                infos = reset(reset_mask=np.array([False, True, False]))
                np.testing.assert_array_equal(infos["_prob"], [False, True, False])
            action = actions.integers(6, size=NUM_ENVS)
            *_, infos = envs.step(action)
            per_copy = stub.VectorStep(env_service_pb2.VectorStepRequest(
                handle=handle, actions=tensors.from_numpy(action)), timeout=10)
            self.assert_same_infos(infos, envs._batch_infos(per_copy))
            if "final_obs" in infos:
                finals += 1
                self.assertEqual(infos["final_obs"].dtype, object)
                self.assertEqual(sorted(infos["final_info"]), ["_action_mask", "_prob",
                                                              "action_mask", "prob"])
        self.assertGreaterEqual(finals, 3)  # at steps 4 and 9 for copies 0 and 2, 6 for copy 1

    def test_seeds_and_actions_are_checked(self):
        envs = self.make_vec()
        first, _ = envs.reset(seed=[5, 6, 7])
        np.testing.assert_array_equal(first, envs.reset(seed=5)[0])
        with self.assertRaises(ValueError):
            envs.reset(seed=[5, 6])
        with self.assertRaises(ValueError):
            envs.reset(seed=[5, -1, 7])
        with self.assertRaises(gymrpc.InvalidArgumentError) as caught:
            envs.step(np.zeros(NUM_ENVS + 1, dtype=np.int64))
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        with self.assertRaises(gymrpc.InvalidArgumentError):
            envs.step(np.array([0, 6, 0]))
        with self.assertRaises(ValueError):
            gymrpc.make_vec("Taxi-v3", 0, self.target)
        with self.assertRaises(ValueError):
            gymrpc.make_vec("Taxi-v3", 2, self.target, autoreset_mode="Sometimes")

    def test_any_list_of_seeds_seeds_each_copy_as_gymnasiums_sync_vector_env_does(self):
        # Copy i reset with seeds[i], as gymnasium.vector.SyncVectorEnv resets its copy i.
        envs = self.make_vec()
        starts = [reference.Taxi().reset(seed)[0] for seed in (3, 1, 4)]
        observations, infos = envs.reset(seed=[3, 1, 4])
        self.assertEqual(observations.tolist(), starts)
        self.assertEqual(infos["_prob"].tolist(), [True] * NUM_ENVS)
        self.assertEqual(infos["action_mask"].shape, (NUM_ENVS, 6))
        for index, seed in enumerate((3, 1, 4)):
            np.testing.assert_array_equal(infos["action_mask"][index],
                                          reference.Taxi().reset(seed)[1]["action_mask"])
        # Repeated seeds, and seeds beyond the first copy's wrap-around.
        repeated, _ = envs.reset(seed=[2**64 - 1, 2**64 - 1, 0])
        self.assertEqual(repeated.tolist(), [reference.Taxi().reset(2**64 - 1)[0]] * 2 +
                         [reference.Taxi().reset(0)[0]])
        # None goes on with that copy's generator; a mask resets only its copies.
        envs.reset(seed=[7, 7, 7])
        following = reference.Taxi()
        following.reset(7)
        mixed, _ = envs.reset(seed=[9, None, 11])
        self.assertEqual(mixed.tolist(), [reference.Taxi().reset(9)[0], following.reset()[0],
                                          reference.Taxi().reset(11)[0]])
        masked, infos = envs.reset(seed=[5, 6, 8], options={
            "reset_mask": np.array([False, True, True])})
        self.assertEqual(masked.tolist(), [mixed[0], reference.Taxi().reset(6)[0],
                                           reference.Taxi().reset(8)[0]])
        self.assertEqual(infos["_prob"].tolist(), [False, True, True])
        # Gymnasium's np_random takes an int seed.
        envs.reset(seed=12)
        self.assertEqual(envs.np_random.bit_generator.state,
                         np.random.default_rng(12).bit_generator.state)

    def test_vector_environments_do_not_render(self):
        with self.assertRaises(ValueError) as caught:
            gymrpc.make_vec("Taxi-v3", 2, self.target, render_mode="ansi")
        self.assertIn("vectorization_mode", str(caught.exception))
        self.assertIsNone(self.make_vec(render_mode=None).render())

    def test_close_is_idempotent_and_frees_the_copies(self):
        with gymrpc.make_vec("Taxi-v3", 2, self.target) as envs:
            envs.reset(seed=0)
            handle = envs.handle
        self.assertTrue(envs.closed)
        envs.close()
        with self.assertRaises(gymrpc.FailedPreconditionError):
            envs.step(np.zeros(2, dtype=np.int64))
        with grpc.insecure_channel(self.target) as channel:
            stub = env_service_pb2_grpc.EnvServiceStub(channel)
            with self.assertRaises(grpc.RpcError) as caught:
                stub.VectorReset(env_service_pb2.VectorResetRequest(handle=handle), timeout=10)
        self.assertEqual(caught.exception.code(), grpc.StatusCode.NOT_FOUND)


if __name__ == "__main__":
    unittest.main()
