"""The space classes: what Gymnasium's Box, Discrete and Dict promise."""
import numpy as np
import pytest

from wire import Box, Dict, Discrete


def test_box():
    b = Box(0.0, 1.0, (2, 3), np.float32, seed=1)
    x = b.sample()
    assert x.shape == (2, 3) and x.dtype == np.float32 and b.contains(x) and x in b
    assert not b.contains(np.full((2, 3), 2.0, np.float32))
    assert not b.contains(np.zeros((3, 2), np.float32))
    assert not b.contains(np.zeros((2, 3), np.float64))  # would lose precision
    u = Box(-np.inf, np.inf, (4,), np.float32)
    assert u.contains(np.array([1e30, -1e30, 0, 1], np.float32)) and np.all(np.isfinite(u.sample()))
    assert b == Box(0.0, 1.0, (2, 3), np.float32) and b != u
    # Bounds as arrays give the shape; integer boxes reach their high.
    a = Box(np.zeros(3), np.ones(3))
    assert a.shape == (3,) and a.contains([0.5, 0.5, 0.5]) and not a.contains([2, 0, 0])
    assert Box(0, 255, (2000,), np.uint8, seed=1).sample().max() == 255
    with pytest.raises(ValueError):
        Box(1.0, 0.0, (2,))


def test_discrete_and_masked_sampling():
    d = Discrete(5, seed=3)
    assert all(d.contains(d.sample()) for _ in range(50))
    assert d.contains(np.int32(4)) and not d.contains(5) and not d.contains(-1)
    assert not d.contains(1.0) and not d.contains(True)
    mask = np.array([0, 1, 0, 1, 0], np.uint8)
    draws = {d.sample(mask) for _ in range(200)}
    assert draws == {1, 3}
    assert d.sample(np.zeros(5, np.uint8)) == 0
    with pytest.raises(ValueError):
        d.sample(np.array([0, 0.5, 0, 1, 0]))
    for bad in (-1, 0, 2.7, True):
        with pytest.raises((TypeError, ValueError)):
            Discrete(bad)
    d.seed(7)
    first = [d.sample() for _ in range(10)]
    d.seed(7)
    assert first == [d.sample() for _ in range(10)]


def test_dict():
    s = Dict({"grid": Box(0, 1, (2, 2)), "vector": Box(-1, 1, (3,))}, seed=0)
    s.seed(4)
    x = s.sample()
    assert s.contains(x) and set(s.keys()) == {"grid", "vector"}
    assert not s.contains({"grid": x["grid"]})
    assert s["grid"].shape == (2, 2)
    assert list(s) == ["grid", "vector"] and len(s) == 2 and dict(s.items())["vector"] is s["vector"]
    # A seed at construction seeds the subspaces.
    a = Dict({"a": Discrete(100)}, seed=1)
    b = Dict(a=Discrete(100), seed=1)
    assert [a.sample()["a"] for _ in range(5)] == [b.sample()["a"] for _ in range(5)]
