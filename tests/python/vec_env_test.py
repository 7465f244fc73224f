"""wire.VecEnv: views of wire's buffers (no copies), the C++ API's episode
ends, determinism whatever the thread count, and the GIL released."""
import threading
import time

import numpy as np
import pytest

import wire


def run(vec, steps, seed=0):
    """Per step (reward, terminated, vector) copies under masked random actions."""
    grid, vector, mask = vec.reset()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(steps):
        g, v, m, r, c, term, trunc = vec.step(vec.random_actions(mask, rng))
        out.append((r.copy(), trunc.copy(), v.copy()))
    return out


def test_arrays_are_views_of_wires_buffers_and_the_same_objects_every_step(scenario):
    vec = wire.VecEnv(scenario, n_envs=3, threads=2, seed=1)
    grid, vector, mask = vec.reset()
    E, N, A = 3, vec.n_agents, vec.n_actions
    assert grid.shape == (E, N) + vec.observation_space["grid"].shape and grid.dtype == np.float32
    assert vector.shape == (E, N) + vec.observation_space["vector"].shape
    assert mask.shape == (E, N, A) and mask.dtype == np.uint8
    assert not grid.flags.owndata and not vector.flags.owndata and not mask.flags.owndata
    before = vector.__array_interface__["data"][0]
    actions = np.zeros((E, N), np.int32)
    g, v, m, r, c, term, trunc = vec.step(actions)
    assert g is grid and v is vector and m is mask  # the same objects: nothing was made
    assert v.__array_interface__["data"][0] == before
    assert r.shape == (E, N) and c.shape == (E, N, 3) and term.shape == trunc.shape == (E,)
    g2, v2, *_ = vec.step(actions)
    assert np.shares_memory(v2, vector) and v2 is v
    # The buffers change under the views: a step writes into them.
    kept = vector.copy()
    for _ in range(5):
        vec.step(vec.random_actions(mask, np.random.default_rng(2)))
    assert not np.array_equal(kept, vector)


def test_episode_ends_are_truncations_with_final_observations(scenario):
    vec = wire.VecEnv(scenario, n_envs=2, threads=1, seed=3)
    grid, vector, mask = vec.reset()
    zeros = np.zeros((2, vec.n_agents), np.int32)
    for step in range(40):
        g, v, m, r, c, term, trunc = vec.step(zeros)
        if step < 39:
            assert not trunc.any()
    assert trunc.all() and not term.any()  # 40 decisions of 1 s: the time limit
    assert vec.episodes == [1, 1]
    fgrid, fvector, fmask, fstate = vec.final_obs
    assert fstate.shape == (2, vec.shapes["state_size"])
    # The finished episode's last observation differs from the new one's first.
    assert not np.array_equal(fvector, v)
    assert vec.finished_metrics(0)["sim_time"] == pytest.approx(40.0)
    assert vec.infos()[0]["truncated"]


def test_environment_zero_replays_parallel_env_and_threads_change_nothing(scenario):
    one = run(wire.VecEnv(scenario, n_envs=4, threads=1, seed=7), 45)
    two = run(wire.VecEnv(scenario, n_envs=4, threads=2, seed=7), 45)
    for (r1, t1, v1), (r2, t2, v2) in zip(one, two):
        assert np.array_equal(r1, r2) and np.array_equal(t1, t2) and np.array_equal(v1, v2)
    # Environment 0 runs ParallelEnv's episode 0 of the same seed under the same actions.
    vec = wire.VecEnv(scenario, n_envs=2, threads=2, seed=7)
    env = wire.ParallelEnv(scenario)
    grid, vector, mask = vec.reset()
    obs, infos = env.reset(seed=7)
    assert np.array_equal(obs["responder_0"]["vector"], vector[0, 0])
    actions = np.zeros((2, vec.n_agents), np.int32)
    for k in range(10):
        actions[0] = [env.heuristic_actions("greedy")[a] for a in env.possible_agents]
        obs, rewards, *_ = env.step({a: int(actions[0, i]) for i, a in enumerate(env.possible_agents)})
        g, v, m, r, *_ = vec.step(actions)
        assert np.array_equal(obs["responder_1"]["vector"], v[0, 1])
        assert rewards["responder_0"] == r[0, 0]


def test_reset_without_a_seed_goes_on_to_new_episodes(scenario):
    """Judged 30 s in: every episode starts alike (no incident, no operation yet)."""
    vec = wire.VecEnv(scenario, n_envs=2, threads=1, seed=5)
    zeros = np.zeros((2, vec.n_agents), np.int32)

    def thirty_seconds_in(seed=None):
        vec.reset(seed=seed)
        for _ in range(30):
            out = vec.step(zeros)
        return out[1].copy()

    first = thirty_seconds_in()
    second = thirty_seconds_in()
    assert not np.array_equal(first, second)
    assert vec.episodes == [1, 1]
    assert np.array_equal(thirty_seconds_in(seed=5), first)  # a seed starts over
    # Environment 0's episode 1 is ParallelEnv's second episode of the seed.
    env = wire.ParallelEnv(scenario)
    env.reset(seed=5)
    env.reset()
    for _ in range(30):
        obs = env.step({a: 0 for a in env.possible_agents})[0]
    assert np.array_equal(second[0, 0], obs["responder_0"]["vector"])


def test_int64_actions_are_accepted_and_step_relaxed_takes_scores(scenario):
    vec = wire.VecEnv(scenario, n_envs=2, threads=1, seed=1)
    vec.reset()
    vec.step(np.zeros((2, vec.n_agents), np.int64))
    scores = np.zeros((2, vec.n_agents, vec.n_actions), np.float32)
    scores[..., 0] = 1
    out = vec.step_relaxed(scores)
    assert out[3].shape == (2, vec.n_agents)


def test_batched_views(scenario):
    vec = wire.VecEnv(scenario, n_envs=2, threads=2, seed=1)
    vec.reset()
    s = vec.shapes
    assert vec.state().shape == (2, s["state_size"])
    assert vec.constraint_matrix().shape == (2, s["agents"], s["grid"], s["grid"])
    assert vec.graph_snapshot().shape == (2, s["nodes"], 7)


def test_stepping_releases_the_gil(scenario):
    """While one thread is inside a long VecEnv.step (200 environments, about
    0.12 s), the main thread keeps running Python. Held, the GIL would stop
    it for the whole step: its ticks would show a gap nearly as long as the
    step. Judged by that gap, not by speed: a busy machine deschedules the
    main thread for a time slice, far less than half the step."""
    vec = wire.VecEnv(scenario, n_envs=200, threads=1, seed=1)
    zeros = np.zeros((200, vec.n_agents), np.int32)
    vec.reset()
    vec.step(zeros)
    go, span = threading.Barrier(2), []

    def work():
        go.wait()
        t0 = time.perf_counter()
        vec.step(zeros)
        span.extend([t0, time.perf_counter()])

    t = threading.Thread(target=work)
    t.start()
    go.wait()
    ticks = [time.perf_counter()]
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    step = span[1] - span[0]
    inside = [x for x in ticks if span[0] <= x <= span[1]]
    gaps = np.diff([span[0]] + inside + [span[1]])
    assert step > 0.02 and gaps.max() < 0.5 * step, (step, gaps.max(), len(inside))


def test_two_python_threads_step_two_vec_envs(scenario):
    vecs = [wire.VecEnv(scenario, n_envs=2, threads=1, seed=s) for s in (1, 2)]
    zeros = np.zeros((2, vecs[0].n_agents), np.int32)
    for v in vecs:
        v.reset()
    threads = [threading.Thread(target=lambda v=v: [v.step(zeros) for _ in range(20)]) for v in vecs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [v.infos()[0]["time"] for v in vecs] == [20.0, 20.0]


def test_a_second_thread_in_the_same_vec_env_is_refused(scenario):
    vec = wire.VecEnv(scenario, n_envs=2, threads=1, seed=1)
    vec.reset()
    zeros = np.zeros((2, vec.n_agents), np.int32)
    errors = []

    def work():
        try:
            for _ in range(40):
                vec.step(zeros)
        except RuntimeError as e:
            errors.append(str(e))

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all("two threads at once" in e for e in errors)
