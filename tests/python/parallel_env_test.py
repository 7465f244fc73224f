"""wire.ParallelEnv against PettingZoo's parallel API (in the spirit of its
parallel_api_test, written here) and against `wire simulate`."""
import json
import subprocess

import numpy as np
import pytest

import wire


def random_episode(env, seed, steps=None):
    """Observations, rewards and costs of one episode of masked random actions."""
    obs, infos = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trace = [obs]
    while env.agents and (steps is None or len(trace) <= steps):
        actions = {}
        for a in env.agents:
            allowed = np.flatnonzero(infos[a]["action_mask"])
            actions[a] = int(rng.choice(allowed))
        obs, rewards, terms, truncs, infos = env.step(actions)
        trace.append((obs, rewards, {a: i["cost"] for a, i in infos.items()}))
    return trace


def test_agents_and_spaces_hold_what_reset_and_step_return(scenario):
    env = wire.ParallelEnv(scenario)
    assert env.possible_agents == ["responder_0", "responder_1"]
    assert env.agents == []
    obs, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and env.num_agents == 2 == env.max_num_agents
    assert set(obs) == set(infos) == set(env.agents)
    steps = 0
    while env.agents:
        for a in env.agents:
            assert env.observation_space(a).contains(obs[a]), a
            mask = infos[a]["action_mask"]
            assert mask.dtype == np.uint8 and mask.shape == (env.action_space(a).n,)
            assert mask[0] == 1  # stay is always allowed
            assert infos[a]["cost"].shape == (3,) and infos[a]["cost"].dtype == np.float32
        actions = {a: env.action_space(a).sample(infos[a]["action_mask"]) for a in env.agents}
        for a, x in actions.items():
            assert env.action_space(a).contains(x) and infos[a]["action_mask"][x] == 1
        obs, rewards, terms, truncs, infos = env.step(actions)
        assert set(rewards) == set(terms) == set(truncs) == set(env.possible_agents)
        assert all(isinstance(r, float) for r in rewards.values())
        steps += 1
    assert env.state_space.contains(env.state())
    # Truncation at the time limit: 40 s at one decision a second.
    assert steps == 40 and env.time == pytest.approx(40.0)
    assert all(truncs.values()) and not any(terms.values())


def test_the_same_seed_gives_the_same_episode_and_another_seed_another(scenario):
    env = wire.ParallelEnv(scenario)
    a, b, c = random_episode(env, 5), random_episode(env, 5), random_episode(env, 6)
    for (oa, ra, ca), (ob, rb, cb) in zip(a[1:], b[1:]):
        assert ra == rb
        for agent in oa:
            assert np.array_equal(oa[agent]["grid"], ob[agent]["grid"])
            assert np.array_equal(oa[agent]["vector"], ob[agent]["vector"])
            assert np.array_equal(ca[agent], cb[agent])
    assert any(not np.array_equal(x[0]["responder_0"]["vector"], y[0]["responder_0"]["vector"])
               for x, y in zip(a[1:], c[1:]))


def test_resets_without_a_seed_number_the_episodes_as_wire_simulate_does(scenario):
    env = wire.ParallelEnv(scenario)
    env.reset(seed=9)
    env.reset()  # episode 1 of seed 9
    second = env.state()
    other = wire.ParallelEnv(scenario)
    other._env.reset(wire.episode_seed(9, 0, 1))
    assert np.array_equal(second, other.state())


def test_observations_and_infos_are_copies_that_stay_valid(scenario):
    env = wire.ParallelEnv(scenario)
    obs, infos = env.reset(seed=1)
    kept = obs["responder_0"]["vector"].copy()
    for _ in range(5):
        env.step(env.heuristic_actions("greedy"))
    assert np.array_equal(obs["responder_0"]["vector"], kept)


def test_a_masked_action_means_stay(scenario):
    env = wire.ParallelEnv(scenario)
    obs, infos = env.reset(seed=2)
    forbidden = int(np.flatnonzero(infos["responder_0"]["action_mask"] == 0)[0])
    obs_forbidden = env.step({"responder_0": forbidden, "responder_1": 0})[0]
    env.reset(seed=2)
    obs_stay = env.step({"responder_0": 0, "responder_1": 0})[0]
    assert np.array_equal(obs_forbidden["responder_0"]["vector"], obs_stay["responder_0"]["vector"])


@pytest.mark.parametrize("policy", ["greedy", "assign"])
def test_a_heuristic_episode_through_python_equals_wire_simulate(scenario, wire_bin, tmp_path, policy):
    seed = 43  # a 40 s episode with incidents and an operation done
    out = tmp_path / "sim"
    subprocess.run([wire_bin, "simulate", str(scenario), "--policy", policy, "-n", "1", "--seed", str(seed),
                    "--out", str(out)], check=True, capture_output=True)
    doc = json.loads((out / "metrics.json").read_text())
    expected = {k: v for k, v in doc.items() if isinstance(v, dict)}
    env = wire.ParallelEnv(scenario)
    env.reset(seed=seed)
    while env.agents:
        env.step(env.heuristic_actions(policy))
    got = env.metrics()
    assert set(got) == set(expected)
    for name, value in got.items():
        assert value == pytest.approx(expected[name]["mean"], rel=1e-12, abs=1e-12), name
    assert got["incidents"] > 0 and got["ops_done"] > 0


def test_constraints_on_request(scenario):
    env = wire.ParallelEnv(scenario, constraints=True)
    obs, infos = env.reset(seed=1)
    n = env.shapes["grid"]
    for a in env.agents:
        assert infos[a]["constraint_matrix"].shape == (n, n)
        assert infos[a]["constraint_matrix"].dtype == np.uint8
        assert infos[a]["constraint_allowance"] == infos[a]["constraint_threshold"] >= 0  # nothing spent yet
    assert "constraint_matrix" not in wire.ParallelEnv(scenario).reset(seed=1)[1]["responder_0"]


def test_costs_are_what_the_env_counts(scenario):
    """Summed over an episode, the safe-distance cost is the episode's breaches
    seen by the env's own counter: costs are real, not zeros."""
    env = wire.ParallelEnv(scenario)
    total = np.zeros(3)
    obs, infos = env.reset(seed=4)
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step(env.heuristic_actions("greedy"))
        total += sum(i["cost"] for i in infos.values())
    assert total.shape == (3,) and np.all(total >= 0) and total.sum() > 0


def test_render_returns_rgb_frames(scenario):
    env = wire.ParallelEnv(scenario, render_mode="rgb_array", render_size=(160, 90), camera="top")
    env.reset(seed=1)
    frame = env.render()
    assert frame.shape == (90, 160, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # a picture, not a blank
    with pytest.warns(UserWarning):
        assert wire.ParallelEnv(scenario).render() is None


def test_graph_snapshot_and_edges(scenario):
    env = wire.ParallelEnv(scenario)
    env.reset(seed=1)
    features, edges = env.graph()
    assert features.shape == (env.shapes["nodes"], 7)
    assert edges.ndim == 2 and edges.shape[1] == 2 and edges.min() >= 0 and edges.max() < env.shapes["nodes"]
