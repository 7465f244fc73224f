"""Every error is a Python exception with wire's one-line message, never a crash."""
import numpy as np
import pytest

import wire
from conftest import short_scenario


def test_a_bad_scenario_is_a_located_scenario_error(tmp_path, scenario):
    text = scenario.read_text().replace("count: 40", "count: -3", 1)
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    line = next(i + 1 for i, l in enumerate(text.splitlines()) if "count: -3" in l)
    with pytest.raises(wire.ScenarioError) as e:
        wire.ParallelEnv(bad)
    err = e.value
    assert err.file == str(bad) and err.line == line and err.column > 0
    assert err.key == "operations.count"
    assert str(err).startswith(f"{bad}:{line}:{err.column}: operations.count: ")
    assert "\n" not in str(err)
    assert isinstance(err, ValueError) and isinstance(err, wire.Error)


def test_a_missing_or_unreadable_scenario(tmp_path):
    with pytest.raises(wire.ScenarioError, match="no such file"):
        wire.VecEnv(tmp_path / "missing.yaml")
    junk = tmp_path / "junk.yaml"
    junk.write_bytes(b"\x00\xff: [")
    with pytest.raises(wire.ScenarioError):
        wire.ParallelEnv(junk)


def test_a_bad_config_names_its_key(scenario):
    with pytest.raises(wire.ScenarioError, match="env.grid") as e:
        wire.ParallelEnv(scenario, config={"grid": 4})  # must be odd
    assert e.value.key == "env.grid"
    with pytest.raises(wire.ScenarioError, match="env.colour: unknown key"):
        wire.VecEnv(scenario, 2, 1, config={"colour": 1})
    with pytest.raises(wire.ScenarioError, match="env.cell"):
        wire.ParallelEnv(scenario, config={"cell": "big"})
    assert wire.ParallelEnv(scenario, config={"grid": 7}).observation_space("responder_0")["grid"].shape[1:] == (7, 7)


def test_wrong_action_shapes_and_dtypes(scenario):
    vec = wire.VecEnv(scenario, n_envs=2, threads=1)
    vec.reset()
    N = vec.n_agents
    with pytest.raises(wire.ShapeError, match=r"expected shape \(2, 2\), got \(3, 2\)"):
        vec.step(np.zeros((3, N), np.int32))
    with pytest.raises(wire.ShapeError):
        vec.step(np.zeros(2 * N, np.int32))
    with pytest.raises(wire.DTypeError, match="integer"):
        vec.step(np.zeros((2, N), np.float32))
    with pytest.raises(wire.DTypeError):
        vec.step(np.array([["a"] * N] * 2))
    with pytest.raises(wire.ShapeError, match="out of range|action"):
        vec.step(np.full((2, N), 999, np.int32))
    with pytest.raises(wire.DTypeError):
        vec.step_relaxed(np.zeros((2, N, vec.n_actions), np.complex64))
    with pytest.raises(TypeError):
        vec.step([[0] * N] * 2)  # a list is not an array
    env = wire.ParallelEnv(scenario)
    env.reset()
    with pytest.raises(wire.ShapeError, match="no action for responder_1"):
        env.step({"responder_0": 0})
    with pytest.raises(wire.DTypeError):
        env.step({"responder_0": 0.5, "responder_1": 0})
    with pytest.raises(wire.ShapeError):
        env.step({"responder_0": 0, "responder_1": 10 ** 12})
    with pytest.raises(wire.ShapeError, match="no agent"):
        env.step({"responder_0": 0, "responder_1": 0, "responder_9": 0})
    # The environment is still usable after each refusal.
    env.step({"responder_0": 0, "responder_1": 0})


def test_stepping_a_closed_env_or_an_ended_episode(scenario):
    env = wire.ParallelEnv(scenario)
    with pytest.raises(wire.Error, match="call reset"):
        env.step({"responder_0": 0, "responder_1": 0})
    env.reset()
    env.close()
    with pytest.raises(wire.ClosedError):
        env.step({"responder_0": 0, "responder_1": 0})
    with pytest.raises(wire.ClosedError):
        env.reset()
    with pytest.raises(wire.ClosedError):
        env.state()
    vec = wire.VecEnv(scenario, n_envs=2, threads=2)
    grid, vector, mask = vec.reset()
    vec.close()
    assert vec.closed
    with pytest.raises(wire.ClosedError):
        vec.step(np.zeros((2, vec.n_agents), np.int32))
    with pytest.raises(wire.ClosedError):
        vec.reset()
    assert vector.shape[0] == 2 and float(vector.sum()) == float(vector.sum())  # views outlive close safely


def test_render_errors(scenario):
    env = wire.ParallelEnv(scenario, render_mode="rgb_array", render_size=(100000, 10))
    env.reset()
    with pytest.raises(wire.RenderError):
        env.render()
    env = wire.ParallelEnv(scenario, render_mode="rgb_array", camera="follow:7")
    env.reset()
    with pytest.raises(ValueError, match="responders"):
        env.render()
    with pytest.raises(ValueError, match="render_mode"):
        wire.ParallelEnv(scenario, render_mode="human")


def test_scenario_warnings_are_python_warnings(tmp_path):
    late = short_scenario(tmp_path, duration=40, onset=(50, 60), name="late.yaml")
    with pytest.warns(wire.ScenarioWarning, match="onset"):
        wire.ParallelEnv(late)
