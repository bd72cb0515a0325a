#!/usr/bin/env python3
"""A random agent on Taxi-v3 over gRPC, in Python: the twin of random_agent.cc.

It makes the environment, resets it with a seed, steps random actions until
the episode ends, renders it as text and closes it, through the Python client
(client_python/gymrpc), whose environments have Gymnasium's API. Start a
server first (scripts/run), install the client (docs/clients.md: `pip install
./client_python` into .venv), then:

    .venv/bin/python examples/random_agent.py \
        [--target=127.0.0.1:50051] [--env=Taxi-v3] [--seed=42] [--token_file=FILE]

With --token_file (for a server started with --auth_token_file), every call
carries the file's first token as `authorization: Bearer <token>` metadata.

The actions are drawn with action_space.sample() after action_space.seed(seed),
which draws from np.random.default_rng(seed) as the C++ agent does, so both
agents play the same episode.
"""

import argparse
import sys

import gymrpc


def play(env, seed):
    """Plays one episode of random actions and prints what happens."""
    print(f"{env.spec.id}: observations {env.observation_space}, "
          f"actions {env.action_space}")
    observation, _ = env.reset(seed=seed)
    print(f"reset(seed={seed}) -> {observation}")
    print(env.render(), end="")

    env.action_space.seed(seed)
    episode_return = 0.0
    steps = 0
    terminated = truncated = False
    while not (terminated or truncated):
        _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        episode_return += reward
        steps += 1
    print(env.render(), end="")
    ending = "terminated" if terminated else "truncated"
    print(f"episode ended after {steps} steps ({ending}), "
          f"return {episode_return:g}")


def main():
    """Parses the flags, plays an episode, and turns RPC errors into exit 1."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default=gymrpc.DEFAULT_TARGET,
                        help="the server's host:port")
    parser.add_argument("--env", default="Taxi-v3",
                        help="the environment id to make")
    parser.add_argument("--seed", type=int, default=42,
                        help="seeds the reset and the random actions")
    parser.add_argument("--token_file",
                        help="the token for a server started with "
                             "--auth_token_file (the file's first token)")
    args = parser.parse_args()
    token = gymrpc.read_token_file(args.token_file) if args.token_file else None

    try:
        with gymrpc.make(args.env, args.target, render_mode="ansi",
                         token=token) as env:
            play(env, args.seed)
    except gymrpc.Error as error:
        print(error, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
