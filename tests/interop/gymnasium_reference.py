"""Gymnasium's Taxi-v3, CartPole-v1 and Pendulum-v1, rewritten in numpy, as test references.

gymnasium itself is not installed here, so the Python client's trajectories over the wire are
compared with these copies of gymnasium/envs/toy_text/taxi.py and
gymnasium/envs/classic_control/{cartpole,pendulum}.py (Gymnasium 1.x, default kwargs): the same
generator (np.random.default_rng(seed), which gymnasium.utils.seeding.np_random makes), the same
draws in the same order, the same equations. They share no code with the server.
"""

import math

import numpy as np

# Taxi's map: ':' is a gap a taxi drives through, '|' a wall.
TAXI_MAP = [
    "+---------+",
    "|R: | : :G|",
    "| : | : : |",
    "| : : : : |",
    "| | : | : |",
    "|Y| : |B: |",
    "+---------+",
]
TAXI_STANDS = [(0, 0), (0, 4), (4, 0), (4, 3)]


def taxi_encode(row, col, passenger, destination):
    return ((row * 5 + col) * 5 + passenger) * 4 + destination


def taxi_decode(state):
    destination = state % 4
    state //= 4
    passenger = state % 5
    state //= 5
    return state // 5, state % 5, passenger, destination


class Taxi:
    """Taxi-v3 with Gymnasium's TimeLimit(200): reset(seed) and step(action)."""

    MAX_EPISODE_STEPS = 200

    def __init__(self):
        distribution = np.zeros(500)
        for row in range(5):
            for col in range(5):
                for passenger in range(4):
                    for destination in range(4):
                        if passenger != destination:
                            distribution[taxi_encode(row, col, passenger, destination)] += 1
        self._start = distribution / distribution.sum()
        self._rng = None
        self.state = None
        self._steps = 0

    @staticmethod
    def _categorical(probabilities, rng):
        # gymnasium.envs.toy_text.utils.categorical_sample: one uniform draw.
        return int(np.argmax(np.cumsum(probabilities) > rng.random()))

    def reset(self, seed=None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.state = self._categorical(self._start, self._rng)
        self._steps = 0
        return self.state, {"prob": 1.0, "action_mask": self.action_mask(self.state)}

    @staticmethod
    def _open(row, col, side):
        """Whether the taxi at (row, col) can move east (side 1) or west (side -1)."""
        return TAXI_MAP[1 + row][2 * col + 1 + side] == ":"

    def action_mask(self, state):
        row, col, passenger, destination = taxi_decode(state)
        mask = np.zeros(6, dtype=np.int8)
        mask[0] = row < 4
        mask[1] = row > 0
        mask[2] = col < 4 and self._open(row, col, 1)
        mask[3] = col > 0 and self._open(row, col, -1)
        mask[4] = passenger < 4 and (row, col) == TAXI_STANDS[passenger]
        mask[5] = passenger == 4 and (row, col) in TAXI_STANDS
        return mask

    def step(self, action):
        row, col, passenger, destination = taxi_decode(self.state)
        reward, terminated = -1.0, False
        if action == 0:
            row = min(row + 1, 4)
        elif action == 1:
            row = max(row - 1, 0)
        elif action == 2 and self._open(row, col, 1):
            col = min(col + 1, 4)
        elif action == 3 and self._open(row, col, -1):
            col = max(col - 1, 0)
        elif action == 4:
            if passenger < 4 and (row, col) == TAXI_STANDS[passenger]:
                passenger = 4
            else:
                reward = -10.0
        elif action == 5:
            if passenger == 4 and (row, col) == TAXI_STANDS[destination]:
                passenger, terminated, reward = destination, True, 20.0
            elif passenger == 4 and (row, col) in TAXI_STANDS:
                passenger = TAXI_STANDS.index((row, col))
            else:
                reward = -10.0
        # The transition is deterministic, but Gymnasium still draws it from P[s][a].
        self._categorical([1.0], self._rng)
        self.state = taxi_encode(row, col, passenger, destination)
        self._steps += 1
        truncated = self._steps >= self.MAX_EPISODE_STEPS
        info = {"prob": 1.0, "action_mask": self.action_mask(self.state)}
        return self.state, reward, terminated, truncated, info


class CartPole:
    """CartPole-v1 with the Euler integrator, as Gymnasium computes it (float64 state)."""

    GRAVITY, MASS_CART, MASS_POLE, LENGTH, FORCE, TAU = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    THETA_LIMIT, X_LIMIT = 12 * 2 * math.pi / 360, 2.4

    def reset(self, seed):
        self.state = np.random.default_rng(seed).uniform(low=-0.05, high=0.05, size=(4,))
        return np.array(self.state, dtype=np.float32)

    def step(self, action):
        x, x_dot, theta, theta_dot = self.state
        force = self.FORCE if action == 1 else -self.FORCE
        total_mass = self.MASS_CART + self.MASS_POLE
        pole_mass_length = self.MASS_POLE * self.LENGTH
        costheta, sintheta = math.cos(theta), math.sin(theta)
        temp = (force + pole_mass_length * theta_dot**2 * sintheta) / total_mass
        theta_acc = (self.GRAVITY * sintheta - costheta * temp) / (
            self.LENGTH * (4.0 / 3.0 - self.MASS_POLE * costheta**2 / total_mass))
        x_acc = temp - pole_mass_length * theta_acc * costheta / total_mass
        x = x + self.TAU * x_dot
        x_dot = x_dot + self.TAU * x_acc
        theta = theta + self.TAU * theta_dot
        theta_dot = theta_dot + self.TAU * theta_acc
        self.state = np.array([x, x_dot, theta, theta_dot])
        terminated = bool(abs(x) > self.X_LIMIT or abs(theta) > self.THETA_LIMIT)
        return np.array(self.state, dtype=np.float32), 1.0, terminated


class Pendulum:
    """Pendulum-v1 (g = 10), as Gymnasium computes it."""

    MAX_SPEED, MAX_TORQUE, DT, G, M, L = 8.0, 2.0, 0.05, 10.0, 1.0, 1.0

    def reset(self, seed):
        high = np.array([math.pi, 1.0])
        self.state = np.random.default_rng(seed).uniform(low=-high, high=high)
        return self._observation()

    def _observation(self):
        theta, theta_dot = self.state
        return np.array([math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)

    def step(self, torque):
        theta, theta_dot = self.state
        u = float(np.clip(torque, -self.MAX_TORQUE, self.MAX_TORQUE)[0])
        normalized = ((theta + math.pi) % (2 * math.pi)) - math.pi
        cost = normalized**2 + 0.1 * theta_dot**2 + 0.001 * u**2
        theta_dot = theta_dot + (3 * self.G / (2 * self.L) * math.sin(theta)
                                 + 3.0 / (self.M * self.L**2) * u) * self.DT
        theta_dot = float(np.clip(theta_dot, -self.MAX_SPEED, self.MAX_SPEED))
        self.state = np.array([theta + theta_dot * self.DT, theta_dot])
        return self._observation(), -cost
