"""wire.ParallelEnv: one environment under PettingZoo's parallel API.

Agents are the responders, "responder_0" .. "responder_{N-1}". Each observes
{"grid": float32 (channels, n, n), "vector": float32 (V,)} and picks one of
Discrete(A) actions; infos[agent]["action_mask"] (uint8, 1 = allowed) says
which are allowed now (a forbidden one means stay), infos[agent]["cost"] the
step's cost per constraint kind (safe_distance, time, resource), as
Safety-Gymnasium does. Observations and infos are copies: they stay valid.
"""
import os
import warnings

import numpy as np

from wire import _wire
from wire.errors import ArgumentError, ClosedError, DTypeError, Error, ScenarioWarning, ShapeError
from wire.spaces import Box, Dict, Discrete


def _model(scenario, stacklevel):
    if isinstance(scenario, _wire.Model):
        return scenario
    try:
        path = os.fspath(scenario)
    except TypeError:
        raise ArgumentError(f"a scenario is a path or a wire.Model, not {type(scenario).__name__}") from None
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    if "\0" in path:
        raise ArgumentError(f"scenario path {path!r} holds a NUL character")
    model = _wire.Model(path)
    for w in model.warnings:
        warnings.warn(w, ScenarioWarning, stacklevel=stacklevel + 1)
    return model


def _integer(value, what, low, high):
    """`value` as an int in [low, high]: Python and NumPy integers only."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ArgumentError(f"{what} must be an integer, got {value!r}")
    if not low <= int(value) <= high:
        raise ArgumentError(f"{what} must be in {low}..{high}, got {int(value)}")
    return int(value)


def _seed(seed):
    return _integer(seed, "seed", 0, 2**64 - 1)


def action_names(n_actions):
    """What each action index does (the order of wire's ActionLayout)."""
    moves = n_actions - 4
    return ["stay"] + [f"move_{k}" for k in range(moves)] + ["respond", "pickup", "drop"]


def observation_space_of(shapes):
    n, c = shapes["grid"], shapes["channels"]
    return Dict({"grid": Box(0.0, 1.0, (c, n, n), np.float32),
                 "vector": Box(-np.inf, np.inf, (shapes["vector_size"],), np.float32)})


class ParallelEnv:
    """PettingZoo-style parallel environment over one wire scenario.

    scenario_path: a YAML scenario (or a wire.Model from wire.load).
    config: keys of the scenario's `env:` section to override (grid, cell,
        max_moves, max_incidents, unsafe_budget).
    render_mode: None or "rgb_array" (render() returns (H, W, 3) uint8).
    constraints: add the ground-truth constraint matrix M_c (uint8 n x n),
        h_c (the unsafe decisions the episode still allows) and the episode's
        whole allowance to every agent's infos ("constraint_matrix",
        "constraint_allowance", "constraint_threshold").
    render_size, camera: the frames' (width, height) and "iso", "top" or "follow:N".

    Episodes: reset(seed=S) starts episode 0 of seed S, each later reset()
    without a seed the next one, as `wire simulate --seed S` numbers them
    (episode k is seeded by wire.episode_seed(S, 0, k)); the first seed
    defaults to the scenario's.
    """

    metadata = {"name": "wire_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(self, scenario_path, config=None, render_mode=None, constraints=False,
                 render_size=(640, 360), camera="iso"):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: wire renders only 'rgb_array' (or None)")
        self._model = _model(scenario_path, stacklevel=2)
        if not isinstance(render_size, (tuple, list)) or len(render_size) != 2:
            raise ArgumentError(f"render_size must be (width, height), got {render_size!r}")
        self.render_size = (_integer(render_size[0], "render_size's width", 1, 2**31 - 1),
                            _integer(render_size[1], "render_size's height", 1, 2**31 - 1))
        if not isinstance(camera, str):
            raise ArgumentError(f"camera must be 'iso', 'top' or 'follow:N', got {camera!r}")
        _wire.check_camera(self._model, camera)
        self._env = _wire.Env(self._model, config)
        self.render_mode = render_mode
        self.camera = camera
        self.constraints = bool(constraints)
        self.shapes = self._env.shapes
        self.possible_agents = [f"responder_{i}" for i in range(self.shapes["agents"])]
        self.agents = []
        self.observation_spaces = {a: observation_space_of(self.shapes) for a in self.possible_agents}
        self.action_spaces = {a: Discrete(self.shapes["actions"]) for a in self.possible_agents}
        self.state_space = Box(-np.inf, np.inf, (self.shapes["state_size"],), np.float32)
        self.action_names = action_names(self.shapes["actions"])
        self.cost_names = _wire.cost_names()
        self._seed = self._model.seed
        self._episode = 0

    @property
    def unwrapped(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def scenario(self):
        return self._model

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._seed, self._episode = _seed(seed), 0
        self._env.reset(_wire.episode_seed(self._seed, 0, self._episode))
        self._episode += 1
        self.agents = list(self.possible_agents)
        return self._observations(), self._infos(reset=True)

    def step(self, actions):
        if self._env.closed:
            raise ClosedError("ParallelEnv.step: the environment is closed")
        if not self.agents:
            raise Error("ParallelEnv.step: no episode is running; call reset()")
        a = np.zeros(len(self.possible_agents), np.int32)
        n = self.shapes["actions"]
        for agent in actions:
            if agent not in self.action_spaces:
                raise ShapeError(f"ParallelEnv.step: no agent {agent!r}")
        for i, agent in enumerate(self.possible_agents):
            if agent not in actions:
                raise ShapeError(f"ParallelEnv.step: no action for {agent}")
            x = actions[agent]
            if isinstance(x, np.ndarray) and x.shape == ():
                x = x[()]
            if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)):
                raise DTypeError(f"ParallelEnv.step: the action of {agent} must be an integer, got {x!r}")
            if not 0 <= int(x) < n:
                raise ShapeError(f"ParallelEnv.step: the action of {agent} is {int(x)}, not an action (0..{n - 1})")
            a[i] = x
        info = self._env.step(a)
        reward = self._env.reward
        rewards = {agent: float(reward[i]) for i, agent in enumerate(self.possible_agents)}
        terminations = {agent: info["terminated"] for agent in self.possible_agents}
        truncations = {agent: info["truncated"] for agent in self.possible_agents}
        obs, infos = self._observations(), self._infos()
        if info["terminated"] or info["truncated"]:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def state(self):
        """The global state S (float32), what centralised critics see."""
        return self._env.state()

    def render(self):
        if self.render_mode != "rgb_array":
            warnings.warn("ParallelEnv.render: render_mode is None; make the env with render_mode='rgb_array'",
                          stacklevel=2)
            return None
        return self._env.render(self.render_size[0], self.render_size[1], self.camera)

    def close(self):
        self._env.close()
        self.agents = []

    # Beyond PettingZoo: the baselines, the episode's metrics and G'.
    def heuristic_actions(self, policy):
        """The actions the heuristic `policy` ("idle", "greedy" or "assign")
        takes now, as {agent: action}; stepping with them every step runs
        `wire simulate --policy POLICY`'s episode."""
        a = self._env.heuristic_actions(policy)
        return {agent: int(a[i]) for i, agent in enumerate(self.possible_agents)}

    def metrics(self):
        """The episode's metrics so far (rate_s, rate_f, reward, ...), as `wire simulate` reports them."""
        return self._env.metrics()

    def graph(self):
        """G' now: (node features (|V'|, 7) float32, edges (|E'|, 2) int32)."""
        return self._env.graph_snapshot(), self._env.graph_edges()

    @property
    def time(self):
        return self._env.time

    def _observations(self):
        grid, vector = self._env.grid, self._env.vector
        return {agent: {"grid": grid[i].copy(), "vector": vector[i].copy()}
                for i, agent in enumerate(self.possible_agents)}

    def _infos(self, reset=False):
        mask, cost = self._env.mask, self._env.cost
        infos = {agent: {"action_mask": mask[i].copy(),
                         "cost": np.zeros_like(cost[i]) if reset else cost[i].copy()}
                 for i, agent in enumerate(self.possible_agents)}
        if self.constraints:
            mc, hc = self._env.constraint_matrix(), self._env.constraint_allowance()
            whole = self._env.constraint_threshold()
            for i, agent in enumerate(self.possible_agents):
                infos[agent]["constraint_matrix"] = mc[i]
                infos[agent]["constraint_allowance"] = hc
                infos[agent]["constraint_threshold"] = whole
        return infos
