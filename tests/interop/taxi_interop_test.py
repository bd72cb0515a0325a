#!/usr/bin/env python3
"""A Python client plays Taxi-v3 over the wire against the real gymrpc-server.

The C++ tests check the server through the C++ client; these check that the
public contract (proto/gymrpc/v1) is enough for another language: the
generated Python stubs alone, with Gymnasium's semantics reproduced in numpy
as the reference. Run by CTest (tests/interop/CMakeLists.txt), which sets
PYTHONPATH to the generated stubs and GYMRPC_SERVER to the server binary.
"""

import itertools
import os
import select
import signal
import subprocess
import time
import unittest

import grpc
import numpy as np

from gymrpc.v1 import env_service_pb2, env_service_pb2_grpc, tensor_pb2

# Deadline of every RPC, so that a hung server fails a test instead of
# stalling it until CTest's timeout.
RPC_TIMEOUT_SECONDS = 10.0
# Bounds on starting (until the listening line) and stopping the server.
START_TIMEOUT_SECONDS = 30.0
STOP_TIMEOUT_SECONDS = 30.0

TAXI_STATES = 500
TAXI_ACTIONS = 6
# Taxi's actions in order, as its ansi frame names the last one.
TAXI_ACTION_NAMES = ["South", "North", "East", "West", "Pickup", "Dropoff"]
DELIVERY_REWARD = 20.0


def path_from_env(name):
    """Returns the file that environment variable `name` names.

    CTest sets the variables; run by hand, a missing one fails clearly.
    """
    path = os.environ.get(name)
    if not path or not os.path.isfile(path):
        raise RuntimeError(f"set {name} to an existing file (CTest sets it); "
                           f"got {path!r}")
    return path


class ServerProcess:
    """A gymrpc-server on a loopback port that the kernel picks.

    Run as the C++ tests run it (tests/integration/server_process.cc): the
    server prints one line, "gymrpc-server listening on HOST:PORT", once it
    serves, and SIGTERM makes it drain and exit 0.
    """

    LISTENING_PREFIX = "gymrpc-server listening on "

    def __init__(self, server_path, flags=()):
        # stderr (the server's log) is inherited, so CTest shows it on failure.
        self._process = subprocess.Popen(
            [server_path, "--host=127.0.0.1", "--port=0", *flags],
            stdout=subprocess.PIPE)
        try:
            self.target = self._read_target()
        except BaseException:
            self._process.kill()
            self._process.wait(timeout=STOP_TIMEOUT_SECONDS)
            self._process.stdout.close()
            raise

    def _read_target(self):
        """Waits, bounded, for the listening line and returns its host:port."""
        output = b""
        deadline = time.monotonic() + START_TIMEOUT_SECONDS
        while b"\n" not in output:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise RuntimeError("gymrpc-server did not report listening "
                                   f"within {START_TIMEOUT_SECONDS} s; it "
                                   f"printed {output!r}")
            readable, _, _ = select.select([self._process.stdout], [], [],
                                           remaining)
            if not readable:
                continue
            chunk = os.read(self._process.stdout.fileno(), 4096)
            if not chunk:
                raise RuntimeError("gymrpc-server exited before listening "
                                   f"(code {self._process.wait()}); it "
                                   f"printed {output!r}")
            output += chunk
        line = output.split(b"\n", 1)[0].decode()
        if not line.startswith(self.LISTENING_PREFIX):
            raise RuntimeError(f"unexpected first line from gymrpc-server: "
                               f"{line!r}")
        return line[len(self.LISTENING_PREFIX):]

    @property
    def pid(self):
        return self._process.pid

    def stop(self):
        """Sends SIGTERM and returns the exit code.

        A server that hangs is killed, so the code is then -SIGKILL.
        """
        self._process.send_signal(signal.SIGTERM)
        try:
            return self._process.wait(timeout=STOP_TIMEOUT_SECONDS)
        except subprocess.TimeoutExpired:
            self._process.kill()
            return self._process.wait(timeout=STOP_TIMEOUT_SECONDS)
        finally:
            self._process.stdout.close()


def int_action(action):
    """Returns a Discrete action as the contract says it travels.

    That is an int64 scalar tensor.
    """
    return tensor_pb2.Tensor(dtype=tensor_pb2.DTYPE_INT64,
                             int64_values=[action])


def gymnasium_reset_observation(seed):
    """Returns Gymnasium's first Taxi-v3 observation for reset(seed=seed).

    Computed as gymnasium/envs/toy_text/taxi.py and utils/seeding.py do, in
    numpy alone: the uniform initial_state_distrib and categorical_sample on
    np.random.default_rng(seed).
    """
    distribution = np.zeros(TAXI_STATES)
    for row, col, passenger, destination in itertools.product(
            range(5), range(5), range(5), range(4)):
        if passenger < 4 and passenger != destination:
            state = ((row * 5 + col) * 5 + passenger) * 4 + destination
            distribution[state] += 1
    distribution /= distribution.sum()
    rng = np.random.default_rng(seed)
    return int(np.argmax(np.cumsum(distribution) > rng.random()))


class TransitionModel:
    """GetTransitionModel's transitions as parallel numpy arrays."""

    def __init__(self, response):
        transitions = response.transitions
        self.num_states = response.num_states
        self.num_actions = response.num_actions
        self.states = np.array([t.state for t in transitions])
        self.actions = np.array([t.action for t in transitions])
        self.probabilities = np.array([t.probability for t in transitions])
        self.next_states = np.array([t.next_state for t in transitions])
        self.rewards = np.array([t.reward for t in transitions])
        self.terminated = np.array([t.terminated for t in transitions])

    def pair_index(self):
        """Returns each transition's (state, action) pair as one index."""
        return self.states * self.num_actions + self.actions

    def q_values(self, values, gamma):
        """Returns the Q table of `values`.

        Q(s, a) = sum over outcomes of p * (r + gamma * V(s')), with V = 0
        after a terminal transition.
        """
        future = np.where(self.terminated, 0.0, values[self.next_states])
        q = np.zeros((self.num_states, self.num_actions))
        np.add.at(q, (self.states, self.actions),
                  self.probabilities * (self.rewards + gamma * future))
        return q

    def value_iteration(self, gamma, tolerance=1e-10, max_sweeps=10_000):
        """Returns the optimal Q table.

        Gamma 1 converges too on Taxi, where a policy that never delivers
        loses at least 1 a step.
        """
        values = np.zeros(self.num_states)
        for _ in range(max_sweeps):
            q = self.q_values(values, gamma)
            updated = q.max(axis=1)
            if np.max(np.abs(updated - values)) < tolerance:
                return q
            values = updated
        raise AssertionError(f"value iteration (gamma {gamma}) did not "
                             f"converge in {max_sweeps} sweeps")


class TaxiInteropTest(unittest.TestCase):
    """Each test gets its own server, so that none sees another's sessions."""

    def setUp(self):
        self.server = ServerProcess(path_from_env("GYMRPC_SERVER"))
        self.channel = grpc.insecure_channel(self.server.target)
        self.stub = env_service_pb2_grpc.EnvServiceStub(self.channel)

    def tearDown(self):
        self.channel.close()
        self.assertEqual(self.server.stop(), 0,
                         "gymrpc-server did not exit cleanly on SIGTERM")

    # Calls over the wire, with deadlines.

    def make(self, env_id="Taxi-v3", render_mode="", **kwargs):
        request = env_service_pb2.MakeRequest(env_id=env_id,
                                              render_mode=render_mode)
        request.kwargs.update(kwargs)
        return self.stub.Make(request, timeout=RPC_TIMEOUT_SECONDS)

    def reset(self, handle, seed):
        return self.stub.Reset(
            env_service_pb2.ResetRequest(handle=handle, seed=seed),
            timeout=RPC_TIMEOUT_SECONDS)

    def step(self, handle, action):
        """Steps with `action`, an int or a ready Tensor message."""
        if isinstance(action, int):
            action = int_action(action)
        return self.stub.Step(
            env_service_pb2.StepRequest(handle=handle, action=action),
            timeout=RPC_TIMEOUT_SECONDS)

    def render(self, handle):
        return self.stub.Render(env_service_pb2.RenderRequest(handle=handle),
                                timeout=RPC_TIMEOUT_SECONDS).ansi

    def close(self, handle):
        self.stub.Close(env_service_pb2.CloseRequest(handle=handle),
                        timeout=RPC_TIMEOUT_SECONDS)

    def observation(self, tensor):
        """Returns a Taxi observation, checking how it travels.

        The contract says: an int64 scalar inside Discrete(500).
        """
        self.assertEqual(tensor.dtype, tensor_pb2.DTYPE_INT64)
        self.assertEqual(list(tensor.shape), [])
        self.assertEqual(len(tensor.int64_values), 1)
        observation = tensor.int64_values[0]
        self.assertTrue(0 <= observation < TAXI_STATES, observation)
        return observation

    def assert_rpc_error(self, code, detail_fragment, call, *args):
        """Asserts that call(*args) fails with `code` and a helpful detail.

        The detail, the message a person reads, must mention
        `detail_fragment`.
        """
        with self.assertRaises(grpc.RpcError) as caught:
            call(*args)
        error = caught.exception
        self.assertEqual(error.code(), code, error.details())
        self.assertIn(detail_fragment, error.details())

    # The tests.

    def test_list_envs_describes_taxi(self):
        listing = self.stub.ListEnvs(env_service_pb2.ListEnvsRequest(),
                                     timeout=RPC_TIMEOUT_SECONDS)
        specs = {spec.id: spec for spec in listing.envs}
        self.assertIn("Taxi-v3", specs)
        taxi = specs["Taxi-v3"]
        self.assertEqual(taxi.observation_space.WhichOneof("space"),
                         "discrete")
        self.assertEqual(taxi.observation_space.discrete.n, TAXI_STATES)
        self.assertEqual(taxi.observation_space.discrete.start, 0)
        self.assertEqual(taxi.action_space.WhichOneof("space"), "discrete")
        self.assertEqual(taxi.action_space.discrete.n, TAXI_ACTIONS)
        self.assertEqual(taxi.action_space.discrete.start, 0)
        self.assertTrue(taxi.HasField("max_episode_steps"))
        self.assertEqual(taxi.max_episode_steps, 200)
        self.assertTrue(taxi.HasField("reward_threshold"))
        self.assertEqual(taxi.reward_threshold, 8.0)
        self.assertEqual(list(taxi.render_modes), ["ansi", "rgb_array"])
        self.assertEqual(taxi.render_fps, 4)  # Gymnasium's metadata["render_fps"]
        self.assertTrue(taxi.has_transition_model)

    def test_reset_seeds_like_gymnasium(self):
        handle = self.make().handle
        for seed in range(10):
            with self.subTest(seed=seed):
                reset = self.reset(handle, seed)
                self.assertEqual(self.observation(reset.observation),
                                 gymnasium_reset_observation(seed))
                self.assertEqual(reset.info["prob"], 1.0)

    def test_transition_model_covers_every_state_and_action(self):
        handle = self.make().handle
        model = TransitionModel(self.stub.GetTransitionModel(
            env_service_pb2.GetTransitionModelRequest(handle=handle),
            timeout=RPC_TIMEOUT_SECONDS))
        self.assertEqual(model.num_states, TAXI_STATES)
        self.assertEqual(model.num_actions, TAXI_ACTIONS)
        pairs = model.pair_index()
        # Ordered by state, then action, as the contract promises.
        self.assertTrue(np.all(np.diff(pairs) >= 0))
        num_pairs = TAXI_STATES * TAXI_ACTIONS
        self.assertEqual(np.count_nonzero(
            np.bincount(pairs, minlength=num_pairs)), num_pairs)
        np.testing.assert_allclose(
            np.bincount(pairs, weights=model.probabilities,
                        minlength=num_pairs), 1.0, rtol=0, atol=1e-12)
        self.assertTrue(np.all((0 <= model.next_states)
                               & (model.next_states < TAXI_STATES)))

    def test_value_iteration_agent_solves_taxi(self):
        made = self.make()
        handle = made.handle
        model = TransitionModel(self.stub.GetTransitionModel(
            env_service_pb2.GetTransitionModelRequest(handle=handle),
            timeout=RPC_TIMEOUT_SECONDS))
        policy = model.value_iteration(gamma=0.99).argmax(axis=1)
        # Taxi is deterministic and every step costs the same, so the
        # discounted-optimal policy is also undiscounted-optimal: its returns
        # are the undiscounted optimal values.
        optimal_returns = model.value_iteration(gamma=1.0).max(axis=1)

        returns = []
        for seed in range(20):
            with self.subTest(seed=seed):
                observation = self.observation(
                    self.reset(handle, seed).observation)
                predicted = optimal_returns[observation]
                episode_return = 0.0
                for steps in range(1, made.spec.max_episode_steps + 1):
                    step = self.step(handle, int(policy[observation]))
                    observation = self.observation(step.observation)
                    episode_return += step.reward
                    if step.terminated or step.truncated:
                        break
                self.assertTrue(step.terminated)
                self.assertFalse(step.truncated)
                self.assertEqual(step.reward, DELIVERY_REWARD)
                self.assertLessEqual(steps, 20)
                self.assertGreaterEqual(episode_return, 0.0)
                self.assertEqual(episode_return, predicted)
                returns.append(episode_return)
        self.assertGreater(np.mean(returns), made.spec.reward_threshold)

    def test_render_names_each_action_and_info_has_mask(self):
        handle = self.make(render_mode="ansi").handle
        reset = self.reset(handle, 3)
        observation = self.observation(reset.observation)
        mask = list(reset.info["action_mask"])
        rng = np.random.default_rng(0)
        # Every action ten times, in a random order.
        actions = np.concatenate([rng.permutation(TAXI_ACTIONS)
                                  for _ in range(10)])
        for action in actions.tolist():
            with self.subTest(action=TAXI_ACTION_NAMES[action]):
                step = self.step(handle, action)
                after = self.observation(step.observation)
                # Gymnasium's action_mask marks the actions that change the
                # state, so the mask before the step predicts whether it did.
                self.assertEqual(mask[action] == 1, after != observation)
                frame = self.render(handle)
                self.assertIn("+---------+", frame)
                self.assertEqual(frame.rstrip("\n").splitlines()[-1].strip(),
                                 f"({TAXI_ACTION_NAMES[action]})")
                self.assertEqual(step.info["prob"], 1.0)
                mask = list(step.info["action_mask"])
                self.assertEqual(len(mask), TAXI_ACTIONS)
                self.assertTrue(all(bit in (0.0, 1.0) for bit in mask), mask)
                observation = after
                if step.terminated or step.truncated:
                    reset = self.reset(handle, 3)
                    observation = self.observation(reset.observation)
                    mask = list(reset.info["action_mask"])

    def test_unknown_env_id_is_not_found_and_names_taxi_v3(self):
        self.assert_rpc_error(grpc.StatusCode.NOT_FOUND, "Taxi-v3",
                              self.make, "Taxi-v2")

    def test_unknown_kwarg_is_invalid_argument_naming_it(self):
        self.assert_rpc_error(grpc.StatusCode.INVALID_ARGUMENT, "is_windy",
                              lambda: self.make(is_windy=True))

    def test_refused_actions_change_nothing(self):
        handle = self.make(render_mode="ansi").handle
        twin = self.make(render_mode="ansi").handle
        self.reset(handle, 0)
        self.reset(twin, 0)
        self.assert_rpc_error(grpc.StatusCode.INVALID_ARGUMENT, "Discrete(6)",
                              self.step, handle, 6)
        float_action = tensor_pb2.Tensor(dtype=tensor_pb2.DTYPE_FLOAT64,
                                         float64_values=[1.0])
        self.assert_rpc_error(grpc.StatusCode.INVALID_ARGUMENT, "float64",
                              self.step, handle, float_action)
        # The environment steps on as its twin, which was never refused,
        # does: same observation, reward, info and frame.
        self.assertEqual(self.step(handle, 0), self.step(twin, 0))
        self.assertEqual(self.render(handle), self.render(twin))

    def test_step_before_reset_is_failed_precondition(self):
        handle = self.make().handle
        self.assert_rpc_error(grpc.StatusCode.FAILED_PRECONDITION, "Reset",
                              self.step, handle, 0)

    def test_step_after_close_is_not_found(self):
        handle = self.make().handle
        self.reset(handle, 0)
        self.close(handle)
        self.assert_rpc_error(grpc.StatusCode.NOT_FOUND, "closed",
                              self.step, handle, 0)


if __name__ == "__main__":
    unittest.main()
