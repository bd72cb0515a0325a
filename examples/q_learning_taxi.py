#!/usr/bin/env python3
"""Tabular Q-learning on Taxi-v3, trained over gRPC from Python.

The twin of q_learning_taxi.cc, written as a Gymnasium tutorial would write it:
the environment is gymrpc.make("Taxi-v3"), and nothing else knows it is remote.
Start a server first (scripts/run), install the client (docs/clients.md:
`pip install ./client_python` into .venv), then:

    .venv/bin/python examples/q_learning_taxi.py \
        [--target=127.0.0.1:50051] [--episodes=2000] [--seed=0] [--eval_episodes=100]

It prints the learning curve in ten slices of the training episodes, then the
greedy policy's mean return over fresh seeded episodes that training never saw
(Taxi's optimum averages about 7.9 over its start states).
"""

import argparse
import sys
import time

import numpy as np

import gymrpc

# Evaluation episodes are reset with seeds from here on, far from the training
# episodes' generator, as the C++ examples do.
EVAL_SEED_BASE = 3_000_000


def linear_epsilon(episode, decay_episodes, start=1.0, end=0.0):
    """Exploration from `start` down to `end` over `decay_episodes`, then flat.

    Ending at 0 still explores: the table starts at 0, above what almost every
    (state, action) is worth (a step costs 1), so greedy choices keep trying
    what was not tried yet.
    """
    fraction = min(episode / decay_episodes, 1.0)
    return start + fraction * (end - start)


def greedy(q_row, rng):
    """The best action of a Q-table row, ties broken at random.

    Taking the first maximum instead would steer every untried state the same
    way (South) while the table is still all zeros.
    """
    return int(rng.choice(np.flatnonzero(q_row == q_row.max())))


def train(env, episodes, seed, learning_rate, discount):
    """Q-learning for `episodes` episodes; returns the Q table, the episodes'
    returns and lengths, and the steps taken."""
    rng = np.random.default_rng(seed)
    q = np.zeros((env.observation_space.n, env.action_space.n))
    returns, lengths = [], []
    # The first reset seeds the environment; later resets go on with its
    # generator, as in Gymnasium.
    observation, _ = env.reset(seed=seed)
    for episode in range(episodes):
        if episode:
            observation, _ = env.reset()
        epsilon = linear_epsilon(episode, decay_episodes=episodes / 2)
        episode_return, length = 0.0, 0
        terminated = truncated = False
        while not (terminated or truncated):
            if rng.random() < epsilon:
                action = int(rng.integers(env.action_space.n))
            else:
                action = greedy(q[observation], rng)
            next_observation, reward, terminated, truncated, _ = env.step(action)
            # Bootstrap through the time limit; only the MDP's end has no future.
            future = 0.0 if terminated else discount * q[next_observation].max()
            q[observation, action] += learning_rate * (
                reward + future - q[observation, action])
            observation = next_observation
            episode_return += reward
            length += 1
        returns.append(episode_return)
        lengths.append(length)
    return q, returns, lengths


def evaluate(env, q, episodes):
    """The greedy policy's returns on `episodes` freshly seeded episodes."""
    returns = []
    for index in range(episodes):
        observation, _ = env.reset(seed=EVAL_SEED_BASE + index)
        episode_return = 0.0
        terminated = truncated = False
        while not (terminated or truncated):
            action = int(np.argmax(q[observation]))
            observation, reward, terminated, truncated, _ = env.step(action)
            episode_return += reward
        returns.append(episode_return)
    return returns


def print_learning_curve(returns, lengths, slices=10):
    """Mean return and length over each tenth of the training episodes."""
    bounds = np.linspace(0, len(returns), slices + 1).astype(int)
    for start, end in zip(bounds[:-1], bounds[1:]):
        if end > start:
            print(f"episodes {start + 1:>5}-{end:<5} mean return "
                  f"{np.mean(returns[start:end]):8.2f}, mean length "
                  f"{np.mean(lengths[start:end]):6.1f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default=gymrpc.DEFAULT_TARGET,
                        help="the server's host:port")
    parser.add_argument("--episodes", type=int, default=2000,
                        help="training episodes")
    parser.add_argument("--seed", type=int, default=0,
                        help="seeds the environment and the exploration")
    parser.add_argument("--eval_episodes", type=int, default=100,
                        help="fresh episodes the greedy policy is judged on")
    # Taxi-v3's moves are deterministic, so a step size of 1 is exact: each
    # update takes the observed reward and next state's value as they are.
    parser.add_argument("--learning_rate", type=float, default=1.0)
    parser.add_argument("--discount", type=float, default=0.95)
    parser.add_argument("--token_file",
                        help="the token for a server started with "
                             "--auth_token_file (the file's first token)")
    args = parser.parse_args()
    token = gymrpc.read_token_file(args.token_file) if args.token_file else None

    started = time.monotonic()
    try:
        # One connection, two environments: one to train on, one to evaluate
        # on, so evaluating never disturbs the training episodes' generator.
        with (gymrpc.Connection(args.target, token=token) as connection,
              gymrpc.make("Taxi-v3", connection) as env,
              gymrpc.make("Taxi-v3", connection) as eval_env):
            q, returns, lengths = train(env, args.episodes, args.seed,
                                        args.learning_rate, args.discount)
            print_learning_curve(returns, lengths)
            evaluation = evaluate(eval_env, q, args.eval_episodes)
    except gymrpc.Error as error:
        print(error, file=sys.stderr)
        return 1
    print(f"training and evaluation took {time.monotonic() - started:.1f} s "
          "over the wire")
    print(f"trained {args.episodes} episodes ({sum(lengths)} steps); greedy "
          f"mean return {np.mean(evaluation):g} over {len(evaluation)} fresh "
          "episodes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
