"""wire.VecEnv: E environments stepped together on wire's thread pool.

step() releases the GIL and returns NumPy views of wire's own buffers, the
same array objects every step: no copy is made, and each is valid until the
next step or reset (copy what you keep). An environment whose episode ended
in a step has already started its next one: its slice of the observation is
the new episode's first, and final_obs holds what the finished one ended on.
Environment e's episode k is seeded by wire.episode_seed(seed, e, k), so
results do not depend on `threads`, and environment 0 replays
`wire simulate --seed SEED`. reset(seed=S) starts every environment at its
episode 0 of S; reset() without a seed goes on with each environment's next
episode, as ParallelEnv.reset() does.
"""
import numpy as np

from wire import _wire
from wire.errors import ArgumentError
from wire.parallel_env import _integer, _model, _seed, action_names, observation_space_of
from wire.spaces import Box, Discrete


class VecEnv:
    """n_envs environments of one scenario on `threads` threads.

    reset(seed=None) -> (grid, vector, mask)
        With a seed, episode 0 of it everywhere; without, each environment's
        next episode (the first reset: the constructor's seed).
        grid (E, N, C, n, n) float32, vector (E, N, V) float32, mask (E, N, A) uint8.
    step(actions) -> (grid, vector, mask, reward, cost, terminated, truncated)
        actions (E, N) integers (int32 is read in place); reward (E, N)
        float32, cost (E, N, K) float32, terminated / truncated (E,) uint8.
    step_relaxed(scores) takes (E, N, A) float32 scores (the allowed action
        with the largest is taken) and returns the same.
    final_obs -> (grid, vector, mask, state) of the environments whose
        episode ended in the last step (other slices keep older values).
    """

    def __init__(self, scenario_path, n_envs=8, threads=2, seed=None, config=None):
        self._model = _model(scenario_path, stacklevel=2)
        self.n_envs = _integer(n_envs, "n_envs", 1, 4096)
        self.threads = _integer(threads, "threads", 1, 256)
        self.base_seed = self._model.seed if seed is None else _seed(seed)
        self._v = _wire.VecEnv(self._model, self.n_envs, self.threads, config)
        self._started = False
        self.shapes = self._v.shapes
        self.n_agents, self.n_actions = self.shapes["agents"], self.shapes["actions"]
        self.observation_space = observation_space_of(self.shapes)
        self.action_space = Discrete(self.n_actions)
        self.state_space = Box(-np.inf, np.inf, (self.shapes["state_size"],), np.float32)
        self.action_names = action_names(self.n_actions)
        self.cost_names = _wire.cost_names()

    def reset(self, seed=None):
        if seed is not None:
            self.base_seed = _seed(seed)
            obs = self._v.reset(self.base_seed)
        elif self._started:
            # Each environment's next episode: the one after those it finished,
            # and after the one it is in.
            first = [k + 1 for k in self._v.episodes]
            obs = self._v.reset(self.base_seed, first)
        else:
            obs = self._v.reset(self.base_seed)
        self._started = True
        return obs

    def step(self, actions):
        if type(actions) is not np.ndarray:
            actions = np.asarray(actions)
        return self._v.step(actions)

    def step_relaxed(self, scores):
        if type(scores) is not np.ndarray:
            scores = np.asarray(scores)
        return self._v.step_relaxed(scores)

    @property
    def final_obs(self):
        return self._v.final_obs

    @property
    def episodes(self):
        """Per environment, the episode it is in: the episodes it finished,
        plus those a reset() without a seed skipped."""
        return self._v.episodes

    def infos(self):
        """Per environment, the last step's {time, team_reward, incidents_open, terminated, truncated, blew_up}."""
        return self._v.infos()

    def finished_metrics(self, env):
        """The metrics of the episode environment `env` finished in the last step."""
        return self._v.finished_metrics(env)

    def state(self):
        """The global states, (E, state_size) float32 (a new array)."""
        return self._v.state()

    def constraint_matrix(self):
        """M_c, (E, N, n, n) uint8 (a new array)."""
        return self._v.constraint_matrix()

    def graph_snapshot(self):
        """G' node features, (E, |V'|, 7) float32 (a new array)."""
        return self._v.graph_snapshot()

    def random_actions(self, mask, rng):
        """An allowed action per agent, uniformly: (E, N) int32."""
        return (rng.random(mask.shape) * mask).argmax(-1).astype(np.int32)

    def close(self):
        self._v.close()

    @property
    def closed(self):
        return self._v.closed

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
