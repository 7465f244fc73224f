#!/usr/bin/env python3
"""Random responders on a wire scenario, through the PettingZoo-style API and
through the batched VecEnv; prints what each episode scored.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_rollout.py [SCENARIO] [EPISODES]
"""
import sys
import time

import numpy as np

import wire

scenario = sys.argv[1] if len(sys.argv) > 1 else "scenarios/layout-a-3x6.yaml"
episodes = int(sys.argv[2]) if len(sys.argv) > 2 else 2

# One environment, one episode at a time: masked random actions.
env = wire.ParallelEnv(scenario)
print(f"{scenario}: agents {env.possible_agents}, actions {env.action_names}")
print(f"observation {env.observation_space(env.possible_agents[0])}, state {env.state_space.shape}")
for episode in range(episodes):
    obs, infos = env.reset(seed=episode)
    team_return, costs, start = 0.0, np.zeros(len(env.cost_names)), time.perf_counter()
    while env.agents:
        actions = {a: env.action_space(a).sample(infos[a]["action_mask"]) for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)
        team_return += rewards[env.possible_agents[0]]
        costs += sum(info["cost"] for info in infos.values())
    m = env.metrics()
    print(f"episode {episode}: return {team_return:.1f}, rate_s {m['rate_s']:.3f}, "
          f"incidents {m['incidents']:.0f} ({m['incidents_resolved']:.0f} resolved), "
          f"costs {dict(zip(env.cost_names, costs.round(1)))}, {time.perf_counter() - start:.1f} s")

# Eight environments on two threads: every array is a view of wire's buffers.
with wire.VecEnv(scenario, n_envs=8, threads=2, seed=1) as vec:
    grid, vector, mask = vec.reset()
    rng, steps, start = np.random.default_rng(0), 0, time.perf_counter()
    while sum(vec.episodes) < 8:
        grid, vector, mask, reward, cost, terminated, truncated = vec.step(vec.random_actions(mask, rng))
        steps += vec.n_envs
    print(f"VecEnv: {sum(vec.episodes)} episodes, {steps / (time.perf_counter() - start):.0f} decisions/s")
env.close()
