#!/usr/bin/env python3
"""The Python client's pieces that need no server: its stand-ins for gymnasium.spaces, the
numpy <-> Tensor conversion of every dtype, Struct conversion, Gymnasium's batched infos and
the spec read from an EnvSpec message.

The spaces are checked against Gymnasium's documented behaviour: the same draws from the same
seed (np.random.default_rng, as gymnasium.utils.seeding makes it), the same `contains` rules,
reprs and batched spaces. Run by CTest with PYTHONPATH set to the built package.
"""

import unittest

import numpy as np
from google.protobuf import struct_pb2

from gymrpc import space_proto, spaces, structs, tensors, vector_info
from gymrpc.spec import EnvSpec, KwargSpec
from gymrpc.v1 import env_service_pb2, spaces_pb2, tensor_pb2


def draws(space, count):
    return [space.sample() for _ in range(count)]


class DiscreteTest(unittest.TestCase):

    def test_seeded_samples_are_gymnasiums_draws(self):
        space = spaces.Discrete(6)
        self.assertEqual(space.seed(42), [42])
        rng = np.random.default_rng(42)
        self.assertEqual(draws(space, 50), [rng.integers(6) for _ in range(50)])
        shifted = spaces.Discrete(3, seed=7, start=-1)
        rng = np.random.default_rng(7)
        self.assertEqual(draws(shifted, 50), [-1 + rng.integers(3) for _ in range(50)])

    def test_the_same_seed_repeats_and_another_differs(self):
        first, second, other = spaces.Discrete(500), spaces.Discrete(500), spaces.Discrete(500)
        first.seed(3)
        second.seed(3)
        other.seed(4)
        samples = draws(first, 20)
        self.assertEqual(samples, draws(second, 20))
        other_samples = draws(other, 20)
        self.assertNotEqual(samples, other_samples)
        entropy = spaces.Discrete(2).seed()
        self.assertEqual(len(entropy), 1)
        self.assertIsInstance(entropy[0], int)
        repeat = spaces.Discrete(500, seed=entropy[0])
        unseeded_repeat = spaces.Discrete(500)
        unseeded_repeat.seed(entropy[0])
        self.assertEqual(draws(repeat, 5), draws(unseeded_repeat, 5))

    def test_samples_are_int64_elements_covering_the_space(self):
        space = spaces.Discrete(4, seed=0, start=10)
        samples = draws(space, 400)
        self.assertTrue(all(isinstance(sample, np.int64) for sample in samples))
        self.assertEqual(set(samples), {10, 11, 12, 13})
        self.assertTrue(all(sample in space for sample in samples))
        self.assertEqual((space.shape, space.dtype, space.n, space.start),
                         ((), np.int64, 4, 10))

    def test_contains_takes_integers_only(self):
        space = spaces.Discrete(6)
        for element in (0, 5, np.int64(3), np.int32(3), np.uint8(5), np.array(2), True):
            with self.subTest(element=repr(element)):
                self.assertTrue(space.contains(element))
        for element in (6, -1, 2.0, np.float64(2), np.array([2]), "2", None):
            with self.subTest(element=repr(element)):
                self.assertFalse(element in space)
        self.assertFalse(10 in spaces.Discrete(3, start=-1))
        self.assertTrue(-1 in spaces.Discrete(3, start=-1))

    def test_masks_and_probabilities(self):
        space = spaces.Discrete(6, seed=1)
        mask = np.array([0, 1, 0, 1, 0, 0], dtype=np.int8)
        self.assertEqual(set(space.sample(mask=mask) for _ in range(100)), {1, 3})
        self.assertEqual(space.sample(mask=np.zeros(6, np.int8)), 0)
        probability = np.array([0, 0, 0, 0, 0, 1.0])
        self.assertEqual(space.sample(probability=probability), 5)
        with self.assertRaises(ValueError):
            space.sample(mask=mask.astype(np.int64))
        with self.assertRaises(ValueError):
            space.sample(probability=np.full(6, 0.5))

    def test_repr_equality_and_bad_arguments(self):
        self.assertEqual(repr(spaces.Discrete(6)), "Discrete(6)")
        self.assertEqual(repr(spaces.Discrete(3, start=-1)), "Discrete(3, start=-1)")
        self.assertEqual(spaces.Discrete(3, start=1), spaces.Discrete(3, start=1))
        self.assertNotEqual(spaces.Discrete(3), spaces.Discrete(3, start=1))
        self.assertNotEqual(spaces.Discrete(3), spaces.Discrete(4))
        with self.assertRaises(ValueError):
            spaces.Discrete(0)
        with self.assertRaises(TypeError):
            spaces.Discrete(2.5)
        with self.assertRaises(TypeError):
            spaces.Discrete(2).seed(1.5)
        with self.assertRaises(ValueError):
            spaces.Discrete(2).seed(-1)


class BoxTest(unittest.TestCase):

    def test_shape_dtype_and_bounds(self):
        box = spaces.Box(-1, 1, (2, 3))
        self.assertEqual((box.shape, box.dtype), ((2, 3), np.float32))
        np.testing.assert_array_equal(box.low, np.full((2, 3), -1, np.float32))
        self.assertEqual(box.low.dtype, np.float32)
        from_arrays = spaces.Box(np.array([-1.0, 0.0]), np.array([1.0, np.inf]),
                                 dtype=np.float64)
        self.assertEqual((from_arrays.shape, from_arrays.dtype), ((2,), np.float64))
        self.assertTrue(from_arrays.is_bounded("below"))
        self.assertFalse(from_arrays.is_bounded())
        self.assertTrue(box.is_bounded("both"))

    def test_bounded_samples_are_gymnasiums_uniform_draws(self):
        box = spaces.Box(-2, 2, (3,), seed=5)
        rng = np.random.default_rng(5)
        for _ in range(20):
            sample = box.sample()
            self.assertEqual((sample.dtype, sample.shape), (np.float32, (3,)))
            expected = rng.uniform(low=box.low, high=box.high, size=(3,)).astype(np.float32)
            np.testing.assert_array_equal(sample, expected)
            self.assertIn(sample, box)

    def test_unbounded_and_half_bounded_samples(self):
        box = spaces.Box(np.array([-np.inf, 0.0, -np.inf]), np.array([np.inf, np.inf, 1.0]),
                         dtype=np.float64, seed=2)
        samples = np.array(draws(box, 500))
        self.assertTrue(np.all(np.isfinite(samples)))
        self.assertTrue(np.all(samples[:, 1] >= 0))
        self.assertTrue(np.all(samples[:, 2] <= 1))
        self.assertLess(samples[:, 0].min(), -1)
        self.assertGreater(samples[:, 0].max(), 1)
        self.assertTrue(all(sample in box for sample in samples))

    def test_integer_boxes(self):
        box = spaces.Box(0, 3, (2,), dtype=np.int64, seed=0)
        samples = np.array(draws(box, 300))
        self.assertEqual(samples.dtype, np.int64)
        self.assertEqual(set(samples.ravel().tolist()), {0, 1, 2, 3})
        signed = spaces.Box(-np.inf, 5, (2,), dtype=np.int32)
        self.assertEqual(signed.low[0], np.iinfo(np.int32).min)
        self.assertFalse(signed.bounded_below[0])
        with self.assertRaises(ValueError):
            spaces.Box(-np.inf, 5, (2,), dtype=np.uint8)

    def test_contains_needs_the_shape_bounds_and_a_safe_dtype(self):
        box = spaces.Box(-1, 1, (2,))
        self.assertTrue(np.zeros(2, np.float32) in box)
        self.assertTrue([0.5, -0.5] in box)
        # As in Gymnasium: float64 does not cast safely to float32.
        self.assertFalse(np.zeros(2) in box)
        self.assertFalse(np.zeros(3, np.float32) in box)
        self.assertFalse(np.array([0, 2], np.float32) in box)
        self.assertFalse("ab" in box)
        self.assertTrue(np.zeros(2) in spaces.Box(-1, 1, (2,), dtype=np.float64))

    def test_repr_equality_and_bad_arguments(self):
        self.assertEqual(repr(spaces.Box(-1, 1, (3,))), "Box(-1.0, 1.0, (3,), float32)")
        self.assertEqual(repr(spaces.Box(np.array([0, 1]), np.array([2, 3]), dtype=np.int64)),
                         "Box([0 1], [2 3], (2,), int64)")
        self.assertEqual(spaces.Box(-1, 1, (3,)), spaces.Box(-1.0, 1.0, (3,)))
        self.assertNotEqual(spaces.Box(-1, 1, (3,)), spaces.Box(-1, 2, (3,)))
        self.assertNotEqual(spaces.Box(-1, 1, (3,)), spaces.Box(-1, 1, (3,), np.float64))
        with self.assertRaises(ValueError):
            spaces.Box(1, -1, (2,))
        with self.assertRaises(ValueError):
            spaces.Box(np.nan, 1, (2,))
        with self.assertRaises(ValueError):
            spaces.Box(np.zeros(2), np.ones(3))
        with self.assertRaises(ValueError):
            spaces.Box(0, 1, (2,), dtype=np.complex64)


class MultiDiscreteTest(unittest.TestCase):

    def test_samples_are_gymnasiums_draws_inside_the_space(self):
        space = spaces.MultiDiscrete([3, 5], seed=9, start=[0, 10])
        rng = np.random.default_rng(9)
        for _ in range(50):
            sample = space.sample()
            expected = (rng.random(2) * np.array([3, 5])).astype(np.int64) + [0, 10]
            np.testing.assert_array_equal(sample, expected)
            self.assertEqual(sample.dtype, np.int64)
            self.assertIn(sample, space)

    def test_contains_repr_and_equality(self):
        space = spaces.MultiDiscrete([3, 5], start=[0, 10])
        self.assertEqual((space.shape, space.dtype), ((2,), np.int64))
        self.assertTrue([2, 14] in space)
        self.assertTrue(np.array([0, 10]) in space)
        self.assertFalse([3, 10] in space)
        self.assertFalse([0, 9] in space)
        self.assertFalse([0] in space)
        self.assertEqual(repr(spaces.MultiDiscrete([2, 2])), "MultiDiscrete([2 2])")
        self.assertEqual(repr(space), "MultiDiscrete([3 5], start=[ 0 10])")
        self.assertEqual(space, spaces.MultiDiscrete([3, 5], start=[0, 10]))
        self.assertNotEqual(space, spaces.MultiDiscrete([3, 5]))
        with self.assertRaises(ValueError):
            spaces.MultiDiscrete([3, 0])


class SpaceProtoTest(unittest.TestCase):

    def test_space_messages_become_spaces(self):
        discrete = spaces_pb2.Space(discrete=spaces_pb2.DiscreteSpace(n=4, start=2))
        self.assertEqual(space_proto.space_from_proto(discrete, spaces),
                         spaces.Discrete(4, start=2))
        box = spaces_pb2.Space(box=spaces_pb2.BoxSpace(
            low=[-1, -np.inf], high=[1, np.inf], shape=[2], dtype=tensor_pb2.DTYPE_FLOAT64))
        self.assertEqual(space_proto.space_from_proto(box, spaces),
                         spaces.Box(np.array([-1, -np.inf]), np.array([1, np.inf]),
                                    dtype=np.float64))
        multi = spaces_pb2.Space(multi_discrete=spaces_pb2.MultiDiscreteSpace(nvec=[2, 3]))
        self.assertEqual(space_proto.space_from_proto(multi, spaces),
                         spaces.MultiDiscrete([2, 3]))
        with self.assertRaises(ValueError):
            space_proto.space_from_proto(spaces_pb2.Space(), spaces)

    def test_batched_spaces_are_gymnasiums(self):
        self.assertEqual(space_proto.batch_space(spaces.Discrete(6, start=1), 3, spaces),
                         spaces.MultiDiscrete([6, 6, 6], start=[1, 1, 1]))
        box = space_proto.batch_space(spaces.Box(np.array([-1.0, 0.0]), np.array([1.0, 2.0])),
                                      4, spaces)
        self.assertEqual((box.shape, box.dtype), ((4, 2), np.float32))
        np.testing.assert_array_equal(box.high[3], [1.0, 2.0])
        multi = space_proto.batch_space(spaces.MultiDiscrete([2, 3], start=[0, 5]), 2, spaces)
        self.assertIsInstance(multi, spaces.Box)
        np.testing.assert_array_equal(multi.low, [[0, 5], [0, 5]])
        np.testing.assert_array_equal(multi.high, [[1, 7], [1, 7]])

    def test_actions_travel_in_the_contracts_types(self):
        discrete = spaces.Discrete(6)
        for action in (3, np.int32(3), np.uint8(3), np.array(3), True):
            tensor = space_proto.element_to_tensor(discrete, action, spaces)
            self.assertEqual(tensor.dtype, tensor_pb2.DTYPE_INT64, repr(action))
        # A float is left for the server to refuse.
        self.assertEqual(space_proto.element_to_tensor(discrete, 3.0, spaces).dtype,
                         tensor_pb2.DTYPE_FLOAT64)
        box = spaces.Box(-2, 2, (1,))
        self.assertEqual(space_proto.element_to_tensor(box, [1], spaces).dtype,
                         tensor_pb2.DTYPE_FLOAT32)
        self.assertEqual(space_proto.element_to_tensor(box, np.array([1.0]), spaces).dtype,
                         tensor_pb2.DTYPE_FLOAT64)
        self.assertIsInstance(space_proto.observation_from_tensor(tensors.from_numpy(
            np.int64(7))), np.int64)


class TensorsTest(unittest.TestCase):

    def test_every_dtype_round_trips(self):
        rng = np.random.default_rng(0)
        values = {
            np.float32: rng.normal(size=(2, 3)).astype(np.float32),
            np.float64: rng.normal(size=(4,)),
            np.int32: rng.integers(-2**31, 2**31 - 1, size=(3, 1), dtype=np.int32),
            np.int64: rng.integers(-2**62, 2**62, size=(5,)),
            np.uint8: rng.integers(0, 256, size=(4, 5, 3), dtype=np.uint8),
            np.bool_: rng.random((2, 2)) < 0.5,
        }
        for dtype, array in values.items():
            for shaped in (array, array.reshape(-1)[0], array[:0]):
                with self.subTest(dtype=dtype, shape=np.shape(shaped)):
                    tensor = tensors.from_numpy(shaped)
                    self.assertEqual(tensor.dtype, tensors.wire_dtype(dtype))
                    self.assertEqual(list(tensor.shape), list(np.shape(shaped)))
                    back = tensors.to_numpy(tensor)
                    self.assertEqual(back.dtype, dtype)
                    np.testing.assert_array_equal(back, shaped)
                    # And through the wire format itself.
                    parsed = tensor_pb2.Tensor.FromString(tensor.SerializeToString())
                    np.testing.assert_array_equal(tensors.to_numpy(parsed), shaped)

    def test_python_numbers_and_narrow_types_widen_without_loss(self):
        self.assertEqual(tensors.from_numpy(3).dtype, tensor_pb2.DTYPE_INT64)
        self.assertEqual(tensors.from_numpy(0.5).dtype, tensor_pb2.DTYPE_FLOAT64)
        self.assertEqual(tensors.from_numpy(True).dtype, tensor_pb2.DTYPE_BOOL)
        for dtype in (np.int8, np.int16, np.uint16, np.uint32, np.uint64):
            tensor = tensors.from_numpy(np.array([1, 2], dtype=dtype))
            self.assertEqual((tensor.dtype, list(tensor.int64_values)),
                             (tensor_pb2.DTYPE_INT64, [1, 2]), dtype)
        half = tensors.from_numpy(np.array([0.5], np.float16))
        self.assertEqual((half.dtype, list(half.float32_values)),
                         (tensor_pb2.DTYPE_FLOAT32, [0.5]))
        with self.assertRaises(TypeError):
            tensors.from_numpy(np.array([2**63], dtype=np.uint64))
        with self.assertRaises(TypeError):
            tensors.from_numpy(np.array([1j]))
        with self.assertRaises(TypeError):
            tensors.from_numpy("North")

    def test_malformed_tensors_are_refused(self):
        with self.assertRaises(ValueError):
            tensors.to_numpy(tensor_pb2.Tensor(dtype=tensor_pb2.DTYPE_INT64, shape=[2],
                                               int64_values=[1]))
        with self.assertRaises(ValueError):
            tensors.to_numpy(tensor_pb2.Tensor(dtype=tensor_pb2.DTYPE_UINT8, shape=[2],
                                               uint8_values=b"abc"))
        with self.assertRaises(ValueError):
            tensors.to_numpy(tensor_pb2.Tensor(shape=[1], int64_values=[1]))


class StructsTest(unittest.TestCase):

    def test_numpy_values_travel_as_json_values(self):
        struct = structs.to_struct({"low": np.float32(-0.5), "n": np.int64(3),
                                    "slip": np.array([0.8, 0.1]), "names": ("a", "b"),
                                    "nested": {"flag": np.bool_(True)}, "none": None})
        self.assertEqual(structs.from_struct(struct), {
            "low": -0.5, "n": 3.0, "slip": [0.8, 0.1], "names": ["a", "b"],
            "nested": {"flag": True}, "none": None})
        with self.assertRaises(TypeError):
            structs.to_struct({"when": object()})
        with self.assertRaises(TypeError):
            structs.to_struct({1: "one"})

    def test_infos_carry_numpy_arrays(self):
        struct = struct_pb2.Struct()
        struct.update({"prob": 1.0, "action_mask": [1, 0, 1], "force": [[1.5, 2.0]],
                       "names": ["a"], "mixed": [1, "a"], "flags": [True, False],
                       "inner": {"action_mask": [0, 1]}, "inf": float("inf")})
        info = structs.info_from_struct(struct)
        self.assertEqual(info["prob"], 1.0)
        self.assertEqual(info["inf"], float("inf"))
        self.assertEqual(info["action_mask"].dtype, np.int8)
        np.testing.assert_array_equal(info["action_mask"], [1, 0, 1])
        self.assertEqual(info["inner"]["action_mask"].dtype, np.int8)
        self.assertEqual((info["force"].dtype, info["force"].shape), (np.float64, (1, 2)))
        self.assertEqual((info["names"], info["mixed"], info["flags"]),
                         (["a"], [1.0, "a"], [True, False]))


class VectorInfoTest(unittest.TestCase):

    def test_infos_are_batched_with_masks_as_gymnasium_does(self):
        infos = vector_info.batch_infos([
            {"prob": 1.0, "action_mask": np.array([1, 0], np.int8)},
            {},
            {"prob": 0.5, "final_obs": np.int64(3), "final_info": {"prob": 1.0},
             "label": "x"},
        ], 3)
        np.testing.assert_array_equal(infos["prob"], [1.0, 0.0, 0.5])
        np.testing.assert_array_equal(infos["_prob"], [True, False, True])
        self.assertEqual(infos["action_mask"].shape, (3, 2))
        self.assertEqual(infos["action_mask"].dtype, np.int8)
        np.testing.assert_array_equal(infos["_action_mask"], [True, False, False])
        self.assertEqual(infos["final_obs"].dtype, object)
        self.assertEqual(infos["final_obs"][2], 3)
        self.assertIsNone(infos["final_obs"][0])
        np.testing.assert_array_equal(infos["_final_info"], [False, False, True])
        np.testing.assert_array_equal(infos["final_info"]["prob"], [0.0, 0.0, 1.0])
        np.testing.assert_array_equal(infos["final_info"]["_prob"], [False, False, True])
        self.assertEqual(list(infos["label"]), [None, None, "x"])

    def test_packed_keys_get_the_dtypes_per_copy_infos_get(self):
        present = np.array([True, False, True])
        infos = vector_info.batch_infos([{"label": "a"}, {}, {}], 3)
        vector_info.add_packed(infos, "prob", np.array([1, 0, 1], np.int64), present)
        vector_info.add_packed(infos, "action_mask", np.array([[1, 0], [0, 0], [0, 1]]),
                               present)
        vector_info.add_packed(infos, "done", np.array([True, False, False]), present)
        vector_info.add_packed(infos, "force", np.array([[0.5], [0.0], [-1.5]]), present)
        self.assertEqual(infos["prob"].dtype, np.float64)
        np.testing.assert_array_equal(infos["prob"], [1.0, 0.0, 1.0])
        self.assertEqual((infos["action_mask"].dtype, infos["action_mask"].shape),
                         (np.int8, (3, 2)))
        self.assertEqual(infos["done"].dtype, np.bool_)
        self.assertEqual((infos["force"].dtype, infos["force"].shape), (np.float64, (3, 1)))
        for key in ("prob", "action_mask", "done", "force"):
            np.testing.assert_array_equal(infos[f"_{key}"], present)
        self.assertEqual(list(infos["label"]), ["a", None, None])
        # What batch_infos makes of the same values, one copy at a time.
        per_copy = vector_info.batch_infos([{"prob": 1.0}, {}, {"prob": 1.0}], 3)
        self.assertEqual(per_copy["prob"].dtype, infos["prob"].dtype)
        np.testing.assert_array_equal(per_copy["prob"], infos["prob"])


class SpecTest(unittest.TestCase):

    def test_kwargs_and_reset_options_are_read_alike(self):
        message = env_service_pb2.EnvSpec(id="Toy-v0", max_episode_steps=50)
        kwarg = message.kwargs.add(name="mode", type=env_service_pb2.KWARG_TYPE_STRING,
                                   description="how", choices=["a", "b"])
        kwarg.default_value.string_value = "a"
        rows = message.kwargs.add(name="rows", type=env_service_pb2.KWARG_TYPE_STRING_LIST,
                                  description="the map", max_items=100, max_string_bytes=100)
        rows.default_value.null_value = 0
        option = message.reset_options.add(name="low", type=env_service_pb2.KWARG_TYPE_DOUBLE,
                                           description="lowest start", min=-1.0, max=0.0)
        option.default_value.number_value = -0.05
        flag = message.reset_options.add(name="fixed", type=env_service_pb2.KWARG_TYPE_BOOL)
        flag.default_value.bool_value = False
        spec = EnvSpec.from_proto(message, {"mode": "b"})
        self.assertEqual((spec.id, spec.max_episode_steps, spec.kwargs),
                         ("Toy-v0", 50, {"mode": "b"}))
        self.assertEqual(spec.accepted_kwargs,
                         (KwargSpec("mode", "string", "a", "how", ("a", "b")),
                          KwargSpec("rows", "string_list", None, "the map", max_items=100,
                                    max_string_bytes=100)))
        self.assertEqual(spec.accepted_reset_options, (
            KwargSpec("low", "double", -0.05, "lowest start", (), -1.0, 0.0),
            KwargSpec("fixed", "bool", False, "")))
        self.assertEqual(EnvSpec.from_proto(env_service_pb2.EnvSpec(id="Bare-v0"))
                         .accepted_reset_options, ())


if __name__ == "__main__":
    unittest.main()
