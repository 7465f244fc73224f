#!/usr/bin/env python3
"""The Python side of `wire bench --suite python`: wire.VecEnv stepped from
Python with masked random actions (what bench/python_bench.cpp's C++ figure
does), and ParallelEnv's per-step cost over the bare binding (timed inside the same
steps: the bare step's time is measured around the binding's call).

usage: python_env_bench.py SCENARIO STEPS   (PYTHONPATH=build/python)
prints "vec_steps_per_s X", "parallel_env_us X", "bare_env_us X"
"""
import sys
import time

import numpy as np

import wire


def vec_env(scenario, steps):
    vec = wire.VecEnv(scenario, n_envs=8, threads=2, seed=1)
    grid, vector, mask = vec.reset()
    rng = np.random.default_rng(3)
    for _ in range(20):  # past the first decisions, as the C++ side
        vec.step(vec.random_actions(mask, rng))
    t0 = time.perf_counter()
    for _ in range(steps):
        vec.step(vec.random_actions(mask, rng))
    return steps * vec.n_envs / (time.perf_counter() - t0)


class _TimedEnv:
    """The bare binding's Env, timing its step: what ParallelEnv adds is the
    rest of ParallelEnv.step's time."""

    def __init__(self, env):
        self._env, self.inner = env, 0.0

    def step(self, actions):
        t0 = time.perf_counter()
        info = self._env.step(actions)
        self.inner += time.perf_counter() - t0
        return info

    def __getattr__(self, name):
        return getattr(self._env, name)


def parallel_env_overhead(scenario, steps):
    """µs per step of ParallelEnv.step, and of the bare _wire.Env.step inside
    it (the least of three episodes' means each)."""
    env = wire.ParallelEnv(scenario)
    stay = {a: 0 for a in env.possible_agents}
    timed = _TimedEnv(env._env)
    env._env = timed
    best_total = best_overhead = float("inf")
    for _ in range(3):
        env.reset(seed=1)
        timed.inner = 0.0
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step(stay)
        total = time.perf_counter() - t0
        best_total = min(best_total, total / steps)
        best_overhead = min(best_overhead, (total - timed.inner) / steps)
    return best_total * 1e6, (best_total - best_overhead) * 1e6


def main():
    scenario, steps = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 300
    print("vec_steps_per_s %.3f" % vec_env(scenario, steps))
    p, b = parallel_env_overhead(scenario, min(steps, 250))
    print("parallel_env_us %.3f" % p)
    print("bare_env_us %.3f" % b)


if __name__ == "__main__":
    main()
