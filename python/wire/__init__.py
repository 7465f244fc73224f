"""wire, the Warehouse Incident Response Engine, from Python.

    import wire
    env = wire.ParallelEnv("scenarios/layout-a-2x4.yaml")
    obs, infos = env.reset(seed=1)
    while env.agents:
        actions = {a: env.action_space(a).sample(infos[a]["action_mask"]) for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)

ParallelEnv follows PettingZoo's parallel API; VecEnv steps E environments
on wire's thread pool and returns NumPy views of wire's buffers. docs/python.md
tells the whole API.
"""
from wire._wire import Model, __version__, channel_names, cost_names, episode_seed
from wire.errors import (ArgumentError, BusyError, ClosedError, DTypeError, Error, RenderError, ScenarioError,
                         ScenarioWarning, ShapeError)
from wire.parallel_env import ParallelEnv
from wire.spaces import Box, Dict, Discrete
from wire.vec_env import VecEnv

__all__ = [
    "ArgumentError", "Box", "BusyError", "ClosedError", "DTypeError", "Dict", "Discrete", "Error", "Model", "ParallelEnv", "RenderError",
    "ScenarioError", "ScenarioWarning", "ShapeError", "VecEnv", "channel_names", "cost_names", "episode_seed",
    "load",
]


def load(scenario_path):
    """The scenario at `scenario_path`, loaded once and shared by the
    environments made from it (ParallelEnv and VecEnv take it in place of a path)."""
    from wire.parallel_env import _model
    return _model(scenario_path, stacklevel=2)
