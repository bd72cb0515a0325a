#!/usr/bin/env python3
"""Runs the examples end to end against one server.

The examples are the first code a user runs, so they are tested as a user
runs them: as programs, by exit code and output. Run by CTest
(tests/interop/CMakeLists.txt), which sets GYMRPC_SERVER, GYMRPC_CPP_EXAMPLE
(build/examples/random_agent), GYMRPC_PY_EXAMPLE (examples/random_agent.py),
GYMRPC_PY_Q_LEARNING_EXAMPLE (examples/q_learning_taxi.py), one variable for
each of the other examples and for gymrpc-train, and PYTHONPATH (the built
Python client, which the Python examples inherit).
"""

import itertools
import os
import pathlib
import re
import socket
import struct
import subprocess
import sys
import tempfile
import unittest

# The server fixture is the one the Taxi interop test uses.
from taxi_interop_test import ServerProcess, path_from_env

EXAMPLE_TIMEOUT_SECONDS = 60
# The Python Q-learning example's whole default budget: about 25 s alone on
# the 2-core machine, 76,000 steps over the wire.
PYTHON_TRAINING_TIMEOUT_SECONDS = 180
SEED = 7
# One 5x5 Taxi frame: the top border, five rows of the map, the bottom border.
TAXI_FRAME = re.compile(r"^\+-{9}\+\n(?:\|.*\|\n){5}\+-{9}\+$", re.MULTILINE)
EPISODE_END = re.compile(
    r"^episode ended after \d+ steps \((terminated|truncated)\), "
    r"return -?\d+(\.\d+)?$", re.MULTILINE)
NUMBER = r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?"
# The last line of every training example.
TRAINED = re.compile(
    rf"^trained (\d+) episodes \((\d+) steps\); greedy mean return "
    rf"({NUMBER}) over (\d+) fresh episodes$", re.MULTILINE)


class ExamplesTest(unittest.TestCase):
    """The agents share one server, as two users of a deployment would."""

    @classmethod
    def setUpClass(cls):
        cls.cpp_agent = [path_from_env("GYMRPC_CPP_EXAMPLE")]
        # The interpreter running this test is the one with grpc and numpy.
        cls.python_agent = [sys.executable, path_from_env("GYMRPC_PY_EXAMPLE")]
        cls.python_q_learning_taxi = [
            sys.executable, path_from_env("GYMRPC_PY_Q_LEARNING_EXAMPLE")]
        cls.renderer = [path_from_env("GYMRPC_RENDER_EXAMPLE")]
        cls.pid_baseline = [path_from_env("GYMRPC_PID_EXAMPLE")]
        cls.train = [path_from_env("GYMRPC_TRAIN")]
        cls.q_learning_taxi = [path_from_env("GYMRPC_Q_LEARNING_EXAMPLE")]
        cls.value_iteration = [path_from_env("GYMRPC_VALUE_ITERATION_EXAMPLE")]
        cls.dqn_cart_pole = [path_from_env("GYMRPC_DQN_EXAMPLE")]
        cls.ddpg_pendulum = [path_from_env("GYMRPC_DDPG_EXAMPLE")]
        cls.ddpg_elevator = [path_from_env("GYMRPC_DDPG_ELEVATOR_EXAMPLE")]
        # Last, so that nothing can fail after the server starts and leave it
        # running (tearDownClass is skipped when setUpClass fails).
        cls.server = ServerProcess(path_from_env("GYMRPC_SERVER"))

    @classmethod
    def tearDownClass(cls):
        exit_code = cls.server.stop()
        if exit_code != 0:
            raise AssertionError(f"gymrpc-server exited with {exit_code} on "
                                 "SIGTERM, not 0")

    def run_agent(self, agent, *flags, timeout=EXAMPLE_TIMEOUT_SECONDS):
        """Runs an agent with `flags`, bounded, and returns its result."""
        return subprocess.run(agent + list(flags), capture_output=True,
                              text=True, timeout=timeout, check=False)

    def play(self, agent):
        """Plays the seeded episode with an agent; returns its stdout."""
        result = self.run_agent(agent, f"--target={self.server.target}",
                                f"--seed={SEED}")
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout

    def assert_plays_taxi(self, output):
        """Asserts that an agent's output tells a whole Taxi episode.

        Returns the frames and the episode-end line, to compare agents.
        """
        self.assertIn("Taxi-v3: observations Discrete(500), "
                      "actions Discrete(6)", output)
        self.assertIn(f"reset(seed={SEED}) -> ", output)
        # The frame after reset and the one when the episode ended.
        frames = TAXI_FRAME.findall(output)
        self.assertEqual(len(frames), 2, output)
        episode_end = EPISODE_END.search(output)
        self.assertIsNotNone(episode_end, output)
        return frames, episode_end.group(0)

    def test_cpp_agent_plays_an_episode(self):
        self.assert_plays_taxi(self.play(self.cpp_agent))

    def test_python_agent_plays_an_episode(self):
        self.assert_plays_taxi(self.play(self.python_agent))

    def test_agents_play_the_same_seeded_episode(self):
        # Both draw their actions from numpy's default_rng(seed), the
        # generator the server's environments also use.
        self.assertEqual(
            self.assert_plays_taxi(self.play(self.python_agent)),
            self.assert_plays_taxi(self.play(self.cpp_agent)))

    def test_agents_report_rpc_errors(self):
        # A bound socket that never listens: connections to it are refused.
        with socket.socket() as closed_port:
            closed_port.bind(("127.0.0.1", 0))
            unreachable = f"127.0.0.1:{closed_port.getsockname()[1]}"
            cases = [
                ([f"--target={unreachable}"], "UNAVAILABLE"),
                ([f"--target={self.server.target}", "--env=Taxi-v2"],
                 "NOT_FOUND"),
            ]
            for agent, (flags, code) in itertools.product(
                    [self.cpp_agent, self.python_agent], cases):
                with self.subTest(agent=agent[-1], flags=flags):
                    result = self.run_agent(agent, *flags)
                    self.assertEqual(result.returncode, 1, result.stdout)
                    self.assertIn(code, result.stderr)

    def test_agents_pass_the_token_of_a_server_that_asks_for_one(self):
        with tempfile.TemporaryDirectory() as directory:
            token_file = os.path.join(directory, "tokens")
            with open(token_file, "w") as tokens:
                tokens.write("# the trainers' token\n"
                             "interop-0123456789abcdef0123456789\n")
            server = ServerProcess(path_from_env("GYMRPC_SERVER"),
                                   [f"--auth_token_file={token_file}"])
            try:
                target = f"--target={server.target}"
                with self.subTest("python, with the token"):
                    result = self.run_agent(self.python_agent, target,
                                            f"--seed={SEED}",
                                            f"--token_file={token_file}")
                    self.assertEqual(result.returncode, 0, result.stderr)
                    self.assert_plays_taxi(result.stdout)
                with self.subTest("python, without it"):
                    result = self.run_agent(self.python_agent, target)
                    self.assertEqual(result.returncode, 1, result.stdout)
                    self.assertIn("UNAUTHENTICATED", result.stderr)
                train = ["--env=GridWorld-v0", "--agent=q_learning",
                         "--episodes=5", f"--server={server.target}",
                         "--progress=off"]
                with self.subTest("gymrpc-train, with the token"):
                    result = self.run_agent(
                        self.train, *train, f"--auth_token_file={token_file}")
                    self.assertEqual(result.returncode, 0, result.stderr)
                with self.subTest("gymrpc-train, without it"):
                    result = self.run_agent(self.train, *train)
                    self.assertNotEqual(result.returncode, 0, result.stdout)
                    self.assertIn("UNAUTHENTICATED", result.stderr)
            finally:
                self.assertEqual(server.stop(), 0)

    def test_render_episode_writes_the_frames_it_receives(self):
        with tempfile.TemporaryDirectory() as out:
            frames = pathlib.Path(out) / "cartpole"
            result = self.run_agent(
                self.renderer, f"--target={self.server.target}",
                "--env=CartPole-v1", f"--seed={SEED}", "--steps=12",
                f"--out={frames}")
            self.assertEqual(result.returncode, 0, result.stderr)
            written = sorted(frames.glob("frame_*.png"))
            # The frame after reset, then one per step (a random CartPole
            # episode may end before the 12 steps).
            steps = int(re.search(r"after (\d+) steps", result.stdout)[1])
            self.assertEqual(len(written), steps + 1, result.stdout)
            self.assertGreater(steps, 0)
            for png in written:
                header = png.read_bytes()[:24]
                self.assertEqual(header[:8], b"\x89PNG\r\n\x1a\n", png)
                width, height = struct.unpack(">II", header[16:24])
                self.assertEqual((width, height), (600, 400), png)

    def test_pid_baseline_holds_the_pendulum_for_whole_episodes(self):
        result = self.run_agent(self.pid_baseline,
                                f"--target={self.server.target}",
                                "--env=PendulumCart-v0", "--seeds=2")
        self.assertEqual(result.returncode, 0, result.stderr)
        # Every episode lasts its full 1500 steps: the PID never drops the
        # pole, and keeps it in the reward band most of the time.
        episodes = re.findall(r"^seed \d+: return (\S+) in (\d+) steps$",
                              result.stdout, re.MULTILINE)
        self.assertEqual(len(episodes), 2, result.stdout)
        for episode_return, steps in episodes:
            self.assertEqual(int(steps), 1500)
            self.assertGreater(float(episode_return), 750)
        self.assertIn("PendulumCart-v0 mode=pid: mean return", result.stdout)

    def test_gymrpc_train_learns_the_4x4_grid_and_writes_its_logs(self):
        with tempfile.TemporaryDirectory() as out:
            result = self.run_agent(
                self.train, f"--server={self.server.target}",
                "--env=GridWorld-v0", "--env_kwargs=preset=4x4",
                "--agent=q_learning", "--episodes=300", "--seed=3",
                "--eval_every=50", "--eval_episodes=5", f"--out={out}",
                "--learning_rate=0.5", "--discount=0.9")
            self.assertEqual(result.returncode, 0, result.stderr)
            # The shortest walk to the goal: 6 moves, -1 each but +10 on the last.
            self.assertRegex(
                result.stdout,
                r"^eval mean_return=5 std=0 episodes=5 \(best policy, from step \d+\)$")
            episodes = (pathlib.Path(out) / "episodes.csv").read_text()
            self.assertEqual(len(episodes.splitlines()), 301)
            self.assertTrue(episodes.startswith(
                "episode,total_steps,length,return,terminated,wall_seconds,"))
            evaluations = (pathlib.Path(out) / "eval.csv").read_text()
            self.assertEqual(len(evaluations.splitlines()), 7)
            for policy in ("policy", "best_policy"):
                self.assertTrue((pathlib.Path(out) / policy).is_file())
            # The saved policy evaluates on its own.
            loaded = self.run_agent(
                self.train, f"--server={self.server.target}",
                "--env=GridWorld-v0", "--env_kwargs=preset=4x4",
                "--agent=q_learning", f"--load={out}/best_policy",
                "--eval_episodes=3")
            self.assertEqual(loaded.returncode, 0, loaded.stderr)
            self.assertIn("eval mean_return=5 std=0 episodes=3", loaded.stdout)

    def test_gymrpc_train_refuses_an_unknown_hyperparameter(self):
        result = self.run_agent(
            self.train, f"--server={self.server.target}", "--env=Taxi-v3",
            "--agent=q_learning", "--episodes=1", "--learnig_rate=0.5")
        self.assertEqual(result.returncode, 1, result.stdout)
        self.assertIn("unknown hyperparameter --learnig_rate", result.stderr)
        self.assertIn("learning_rate", result.stderr)

    def test_gymrpc_train_starts_from_the_tuned_hyperparameters(self):
        tuned = self.run_agent(
            self.train, f"--server={self.server.target}", "--env=Taxi-v3",
            "--agent=q_learning", "--episodes=1", "--tuned=true",
            "--discount=0.9")
        self.assertEqual(tuned.returncode, 0, tuned.stderr)
        # The table's learning rate, and the given discount over the table's.
        self.assertIn("learning_rate=0.5 ", tuned.stderr)
        self.assertIn("discount=0.9 ", tuned.stderr)
        untuned = self.run_agent(
            self.train, f"--server={self.server.target}", "--env=Taxi-v3",
            "--agent=dqn", "--steps=1", "--tuned=true")
        self.assertEqual(untuned.returncode, 1, untuned.stdout)
        self.assertIn("no tuned hyperparameters for dqn on Taxi-v3",
                      untuned.stderr)

    def test_q_learning_taxi_trains_and_reports_its_greedy_return(self):
        result = self.run_agent(self.q_learning_taxi,
                                f"--target={self.server.target}",
                                "--episodes=300")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertRegex(
            result.stdout,
            r"^trained 300 episodes \(\d+ steps\); greedy mean return "
            r"-?\d+(\.\d+)? over 100 fresh episodes$")

    def test_python_q_learning_taxi_learns_over_the_wire(self):
        result = self.run_agent(self.python_q_learning_taxi,
                                f"--target={self.server.target}",
                                timeout=PYTHON_TRAINING_TIMEOUT_SECONDS)
        self.assertEqual(result.returncode, 0, result.stderr)
        trained = TRAINED.search(result.stdout)
        self.assertIsNotNone(trained, result.stdout)
        episodes, steps, mean_return, fresh = trained.groups()
        self.assertEqual((int(episodes), int(fresh)), (2000, 100))
        # Taxi's optimum averages 7.9 over its start states; one start the
        # greedy policy cannot finish costs 2 of the mean (200 steps of -1).
        self.assertGreaterEqual(float(mean_return), 7.0, result.stdout)
        self.assertLessEqual(float(mean_return), 8.5, result.stdout)
        curve = [float(value) for value in re.findall(
            rf"^episodes +\d+-\d+ +mean return +({NUMBER}),", result.stdout,
            re.MULTILINE)]
        self.assertEqual(len(curve), 10, result.stdout)
        # From random walks to deliveries: the curve climbs.
        self.assertLess(curve[0], -100)
        self.assertGreater(curve[-1], 5)
        self.assertGreater(int(steps), 2000 * 10)

    def test_value_iteration_prints_the_3x4_table_and_reaches_the_goal(self):
        result = self.run_agent(self.value_iteration,
                                f"--target={self.server.target}")
        self.assertEqual(result.returncode, 0, result.stderr)
        # The 3x4 table for gamma 0.9 of the lecture slides *Embedded AI – DRL
        # for intelligent robotics*, the wall and the terminal cells shown as
        # the map's #, G and P.
        self.assertRegex(
            result.stdout,
            r"(?m)^values \(discount 0\.9\):\n"
            r" +0\.81 +0\.90 +1\.00 +G\n"
            r" +0\.73 +# +0\.90 +P\n"
            r" +0\.66 +0\.73 +0\.81 +0\.73\n")
        # From the start (bottom left), two shortest paths tie; the planner
        # takes the lower action index, Right (>) before Up (^).
        self.assertRegex(
            result.stdout,
            r"(?m)^greedy policy:\n +> +> +> +G\n +\^ +# +\^ +P\n"
            r" +> +> +\^ +<\n")
        self.assertRegex(
            result.stdout,
            r"(?m)^greedy episode \(seed 0\): return 1 in 5 steps$")

    def test_value_iteration_values_drop_when_moves_slip(self):
        result = self.run_agent(self.value_iteration,
                                f"--target={self.server.target}", "--slip",
                                f"--seed={SEED}")
        self.assertEqual(result.returncode, 0, result.stderr)
        top_row = re.search(
            r"(?m)^values \(discount 0\.9\):\n +(\S+) +(\S+) +(\S+) +G$",
            result.stdout)
        self.assertIsNotNone(top_row, result.stdout)
        # A slip can only delay the goal or lead into the pit.
        for value, without_slip in zip(map(float, top_row.groups()),
                                       (0.81, 0.90, 1.00)):
            self.assertGreater(value, 0)
            self.assertLess(value, without_slip)
        self.assertRegex(
            result.stdout,
            rf"(?m)^greedy episode \(seed {SEED}\): "
            rf"return {NUMBER} in \d+ steps$")

    def assert_trains_for(self, example, steps):
        """Runs a training example for `steps`, its evaluation period.

        Exactly one periodic evaluation runs, at the last step, so its policy
        is the one kept. Returns the episodes trained and the final mean.
        """
        result = self.run_agent(example, f"--target={self.server.target}",
                                f"--steps={steps}")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertRegex(
            result.stdout,
            rf"(?m)^kept the policy of step {steps} \(greedy mean return "
            rf"{NUMBER} on the evaluation episodes\)$")
        trained = TRAINED.search(result.stdout)
        self.assertIsNotNone(trained, result.stdout)
        episodes, trained_steps, mean_return, fresh = trained.groups()
        self.assertEqual(int(trained_steps), steps)
        self.assertEqual(int(fresh), 10)
        self.assertGreater(int(episodes), 0)
        return int(episodes), float(mean_return)

    def test_dqn_cart_pole_trains_for_its_step_budget(self):
        _, mean_return = self.assert_trains_for(self.dqn_cart_pole, 2500)
        # CartPole pays 1 a step for at most 500 steps.
        self.assertGreaterEqual(mean_return, 1)
        self.assertLessEqual(mean_return, 500)

    def test_ddpg_pendulum_trains_for_its_step_budget(self):
        episodes, mean_return = self.assert_trains_for(self.ddpg_pendulum,
                                                       2000)
        # Every Pendulum episode is truncated at 200 steps, each paying a
        # reward in [-16.3, 0].
        self.assertEqual(episodes, 10)
        self.assertLessEqual(mean_return, 0)
        self.assertGreaterEqual(mean_return, -16.3 * 200)

    def test_ddpg_elevator_compares_itself_with_the_pid(self):
        result = self.run_agent(self.ddpg_elevator,
                                f"--target={self.server.target}",
                                "--steps=2100", "--compare_episodes=1")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertRegex(result.stdout,
                         r"(?m)^trained 3 episodes \(2100 steps\); ")
        errors = {}
        for name, pattern in (("learned", r"pid \+ ddpg"),
                              ("pid", "pid alone")):
            line = re.search(
                rf"(?m)^{pattern}: mean \|position - setpoint\| ({NUMBER}) "
                rf"mm, mean return {NUMBER} over 1 episodes$", result.stdout)
            self.assertIsNotNone(line, result.stdout)
            errors[name] = float(line.group(1))
        # The PID alone holds the car within millimetres (2.6 mm on average
        # over seeds 0-9); a correction of at most 5 N m cannot make that
        # metres.
        self.assertGreater(errors["pid"], 0.5)
        self.assertLess(errors["pid"], 10)
        self.assertLess(errors["learned"], 100)


if __name__ == "__main__":
    unittest.main()
