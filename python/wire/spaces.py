"""Small space classes duck-typing Gymnasium's Box, Discrete and Dict (shape,
dtype, low/high or n, sample, contains, seed), so wire needs no package
Debian does not ship. gymnasium.spaces can be built from them:
Box(s.low, s.high, s.shape, s.dtype), Discrete(s.n)."""
import numpy as np


class Space:
    def __init__(self, shape, dtype, seed=None):
        self.shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._rng = np.random.default_rng(seed)

    @property
    def np_random(self):
        return self._rng

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Box(Space):
    """Arrays of `shape` with every element in [low, high]. `low` and
    `high` may be scalars (then `shape` is needed) or arrays (which give it)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        if shape is None:
            shape = np.broadcast_shapes(np.shape(low), np.shape(high))
        super().__init__(shape, dtype, seed)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low above high")

    def sample(self):
        """Uniform where bounded (integers: high included), as Gymnasium:
        normal where unbounded both ways, exponential where one way."""
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        if self.dtype.kind in "iu":
            return self._rng.integers(lo, hi, self.shape, endpoint=True).astype(self.dtype)
        out = np.empty(self.shape)
        both, below, above = np.isfinite(lo) & np.isfinite(hi), np.isfinite(lo) & ~np.isfinite(hi), \
            ~np.isfinite(lo) & np.isfinite(hi)
        none = ~np.isfinite(lo) & ~np.isfinite(hi)
        out[both] = self._rng.uniform(lo[both], hi[both])
        out[below] = lo[below] + self._rng.exponential(size=below.sum())
        out[above] = hi[above] - self._rng.exponential(size=above.sum())
        out[none] = self._rng.normal(size=none.sum())
        return out.astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))

    def __repr__(self):
        same = self.low.size and np.all(self.low == self.low.flat[0]) and np.all(self.high == self.high.flat[0])
        lo, hi = (self.low.flat[0], self.high.flat[0]) if same else (self.low, self.high)
        return f"Box({lo}, {hi}, {self.shape}, {self.dtype})"


class Discrete(Space):
    """The integers start .. start + n - 1."""

    def __init__(self, n, seed=None, start=0):
        super().__init__((), np.int64, seed)
        for name, v in (("n", n), ("start", start)):
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
                raise TypeError(f"Discrete: {name} must be an integer, got {v!r}")
        if n <= 0:
            raise ValueError(f"Discrete: n must be positive, got {n}")
        self.n, self.start = int(n), int(start)

    def sample(self, mask=None):
        """A uniform draw; with `mask` (n entries, 1 = allowed, as in
        infos[agent]["action_mask"]) among the allowed ones only."""
        if mask is None:
            return int(self.start + self._rng.integers(self.n))
        mask = np.asarray(mask)
        if mask.shape != (self.n,):
            raise ValueError(f"mask has shape {mask.shape}, expected ({self.n},)")
        if mask.dtype not in (np.int8, np.uint8, np.bool_) or not np.all((mask == 0) | (mask == 1)):
            raise ValueError("mask must hold 0 and 1 (int8, uint8 or bool)")
        allowed = np.flatnonzero(mask)
        if allowed.size == 0:
            return self.start
        return int(self.start + allowed[self._rng.integers(allowed.size)])

    def contains(self, x):
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, (int, np.integer)) or (isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "iu"):
            return self.start <= int(x) < self.start + self.n
        return False

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    def __repr__(self):
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"


class Dict(Space):
    """A dict of named spaces (a mapping of them, or keywords)."""

    def __init__(self, spaces=None, seed=None, **kwargs):
        super().__init__(None, None, None)
        self.spaces = dict(spaces or {}, **kwargs)
        if seed is not None:
            self.seed(seed)

    def seed(self, seed=None):
        """One seed for all (each subspace gets its own, drawn from it), or
        a dict of seeds by name."""
        if isinstance(seed, dict):
            for k, v in seed.items():
                self.spaces[k].seed(v)
            return seed
        rng = np.random.default_rng(seed)
        for s in self.spaces.values():
            s.seed(int(rng.integers(2**63)))
        return [seed]

    def sample(self, mask=None):
        mask = mask or {}
        return {k: s.sample(mask[k]) if k in mask else s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return (isinstance(x, dict) and x.keys() == self.spaces.keys()
                and all(s.contains(x[k]) for k, s in self.spaces.items()))

    def __getitem__(self, key):
        return self.spaces[key]

    def __iter__(self):
        return iter(self.spaces)

    def __len__(self):
        return len(self.spaces)

    def keys(self):
        return self.spaces.keys()

    def values(self):
        return self.spaces.values()

    def items(self):
        return self.spaces.items()

    def __eq__(self, other):
        return isinstance(other, Dict) and self.spaces == other.spaces

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"
