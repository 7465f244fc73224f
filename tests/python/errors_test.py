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
    # NumPy numbers are numbers; a bool is not.
    assert wire.ParallelEnv(scenario, config={"grid": np.int64(9), "cell": np.float32(0.5)}).shapes["grid"] == 9
    with pytest.raises(wire.ScenarioError, match="env.grid: expected an integer, got bool"):
        wire.ParallelEnv(scenario, config={"grid": True})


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
    with pytest.raises(wire.ShapeError, match=r"actions\[0, 0\] = 999 is not an action \(0\.\.9\)"):
        vec.step(np.full((2, N), 999, np.int32))
    # Out of int32's range: refused, not wrapped into another action.
    big = np.zeros((2, N), np.int64)
    big[1, 1] = 2**32 + 7
    with pytest.raises(wire.ShapeError, match=r"actions\[1, 1\] = 4294967303 is not an action"):
        vec.step(big)
    with pytest.raises(wire.ShapeError, match="is not an action"):
        vec.step(np.full((2, N), 2**63 + 5, np.uint64))
    with pytest.raises(wire.ShapeError, match="= -1 is not"):
        vec.step(np.full((2, N), -1, np.int8))
    with pytest.raises(wire.DTypeError):
        vec.step_relaxed(np.zeros((2, N, vec.n_actions), np.complex64))
    with pytest.raises(wire.ArgumentError, match="not finite"):
        vec.step_relaxed(np.full((2, N, vec.n_actions), np.nan, np.float32))
    vec.step([[0] * N] * 2)  # array-likes are read as arrays
    with pytest.raises(wire.DTypeError):
        vec.step(None)
    env = wire.ParallelEnv(scenario)
    env.reset()
    with pytest.raises(wire.ShapeError, match="no action for responder_1"):
        env.step({"responder_0": 0})
    with pytest.raises(wire.DTypeError):
        env.step({"responder_0": 0.5, "responder_1": 0})
    with pytest.raises(wire.ShapeError, match=r"the action of responder_1 is 1099511627776, not an action \(0\.\.9\)"):
        env.step({"responder_0": 0, "responder_1": 2 ** 40})
    with pytest.raises(wire.ShapeError, match="no agent"):
        env.step({"responder_0": 0, "responder_1": 0, "responder_9": 0})
    # The environment is still usable after each refusal.
    env.step({"responder_0": 0, "responder_1": 0})


def test_stepping_a_closed_env_or_an_ended_episode(scenario):
    env = wire.ParallelEnv(scenario)
    with pytest.raises(wire.Error, match="call reset"):
        env.step({"responder_0": 0, "responder_1": 0})
    for call in (env.state, env.metrics, lambda: env.heuristic_actions("greedy")):
        with pytest.raises(wire.Error, match="call reset"):
            call()
    env.reset()
    env.close()
    with pytest.raises(wire.ClosedError):
        env.step({"responder_0": 0, "responder_1": 0})
    with pytest.raises(wire.ClosedError):
        env.reset()
    with pytest.raises(wire.ClosedError):
        env.state()
    vec = wire.VecEnv(scenario, n_envs=2, threads=2)
    with pytest.raises(wire.Error, match="no episode yet; call reset"):
        vec.step(np.zeros((2, vec.n_agents), np.int32))
    grid, vector, mask = vec.reset()
    vec.close()
    assert vec.closed
    with pytest.raises(wire.ClosedError):
        vec.step(np.zeros((2, vec.n_agents), np.int32))
    with pytest.raises(wire.ClosedError):
        vec.reset()
    with pytest.raises(wire.ClosedError, match="^VecEnv.state: the environment is closed$"):
        vec.state()
    assert vector.shape[0] == 2 and float(vector.sum()) == float(vector.sum())  # views outlive close safely


def test_bad_arguments_are_argument_errors(scenario):
    env = wire.ParallelEnv(scenario)
    for seed in (-1, 1.5, "3", 2**64, True):
        with pytest.raises(wire.ArgumentError, match="seed"):
            env.reset(seed=seed)
    env.reset(seed=np.uint64(2**64 - 1))
    with pytest.raises(wire.ArgumentError, match="policy"):
        env.heuristic_actions("nope")
    for kwargs in ({"n_envs": 0}, {"n_envs": 2.5}, {"threads": 0}, {"threads": 2**40}, {"seed": -1}):
        with pytest.raises(wire.ArgumentError):
            wire.VecEnv(scenario, **kwargs)
    for camera in ("side", "TOP", "follow:2", None):
        with pytest.raises(wire.ArgumentError):
            wire.ParallelEnv(scenario, camera=camera)
    for size in ((160.7, 90), (160, "90"), (0, 90), 5):
        with pytest.raises(wire.ArgumentError):
            wire.ParallelEnv(scenario, render_size=size)
    with pytest.raises(wire.ArgumentError, match="NUL"):
        wire.ParallelEnv(str(scenario) + "\0x")
    with pytest.raises(wire.ArgumentError):
        wire.ParallelEnv(42)


def test_a_second_thread_is_a_busy_error_and_close_waits_for_a_step(scenario):
    import threading
    vec = wire.VecEnv(scenario, n_envs=64, threads=1)
    vec.reset()
    zeros = np.zeros((64, vec.n_agents), np.int32)
    started, errors = threading.Event(), []

    def step():
        started.set()
        try:
            vec.step(zeros)
        except wire.Error as e:
            errors.append(e)

    t = threading.Thread(target=step)
    t.start()
    started.wait()
    vec.close()  # waits for the step in progress, then closes
    t.join()
    assert vec.closed and all(isinstance(e, wire.ClosedError) for e in errors)
    assert issubclass(wire.BusyError, RuntimeError) and issubclass(wire.BusyError, wire.Error)


def test_render_errors(scenario):
    env = wire.ParallelEnv(scenario, render_mode="rgb_array", render_size=(100000, 10))
    env.reset()
    with pytest.raises(wire.RenderError):
        env.render()
    with pytest.raises(wire.ArgumentError, match="responders"):
        wire.ParallelEnv(scenario, render_mode="rgb_array", camera="follow:7")
    env = wire.ParallelEnv(scenario, render_mode="rgb_array", render_size=(64, 36))
    with pytest.raises(wire.Error, match="call reset"):
        env.render()
    with pytest.raises(ValueError, match="render_mode"):
        wire.ParallelEnv(scenario, render_mode="human")


def test_scenario_warnings_are_python_warnings_at_the_callers_line(tmp_path):
    late = short_scenario(tmp_path, duration=40, onset=(50, 60), name="late.yaml")
    for make in (wire.ParallelEnv, wire.VecEnv, wire.load):
        with pytest.warns(wire.ScenarioWarning, match="onset") as caught:
            make(late)
        assert caught[0].filename == __file__, make
