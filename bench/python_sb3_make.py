"""The environment factory python_step_bench.py gives the anchors' sb3_dqn_cartpole.py as
--make=python_sb3_make:cart_pole: a remote CartPole-v1 on the server at $GYMRPC_BENCH_TARGET,
with Gymnasium's own arithmetic (physics="gymnasium"), so that it gives the in-process run's
transitions."""

import os

import gymrpc


def cart_pole():
    return gymrpc.make("CartPole-v1", os.environ["GYMRPC_BENCH_TARGET"], physics="gymnasium")
