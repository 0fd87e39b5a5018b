"""Minimal Gymnasium-compatible spaces (``Discrete``, ``MultiDiscrete``, ``Box``), used by
``soaring.env`` when gymnasium is not installed (Debian does not ship it).
They follow gymnasium's attributes and methods: ``shape``, ``dtype``,
``n``/``start``, ``nvec``, ``low``/``high``, ``sample()``, ``contains(x)``,
``seed(seed)``, ``np_random``."""

import numpy as np


class Space:
    def __init__(self, shape, dtype, seed=None):
        self._shape = None if shape is None else tuple(shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        return self._shape

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x):
        return self.contains(x)


class Discrete(Space):
    """The integers start, ..., start + n - 1."""

    def __init__(self, n, seed=None, start=0):
        if int(n) <= 0:
            raise ValueError(f"Discrete n: expected a positive integer, got {n}")
        self.n = np.int64(n)
        self.start = np.int64(start)
        super().__init__((), np.int64, seed)

    def sample(self, mask=None):
        if mask is not None:
            mask = np.asarray(mask, dtype=np.int8)
            choices = np.flatnonzero(mask)
            if choices.size == 0:
                return self.start
            return self.start + np.int64(self.np_random.choice(choices))
        return self.start + np.int64(self.np_random.integers(self.n))

    def contains(self, x):
        # A bool is not an action (an int subclass in Python, but rejected).
        if isinstance(x, (bool, np.bool_)):
            return False
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return int(self.start) <= v < int(self.start + self.n)

    def __repr__(self):
        return f"Discrete({int(self.n)})" if self.start == 0 else f"Discrete({int(self.n)}, start={int(self.start)})"

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start


class MultiDiscrete(Space):
    """Arrays x of shape nvec.shape with 0 <= x[i] < nvec[i] (int64): one
    discrete action per glider of a batch."""

    def __init__(self, nvec, dtype=np.int64, seed=None):
        self.nvec = np.asarray(nvec, dtype=np.int64)
        if self.nvec.ndim == 0 or self.nvec.size == 0 or np.any(self.nvec <= 0):
            raise ValueError(f"MultiDiscrete nvec: expected a non-empty array of positive "
                             f"integers, got {nvec!r}")
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask=None):
        if mask is not None:
            raise ValueError("MultiDiscrete.sample: masks are not supported")
        return self.np_random.integers(self.nvec).astype(self.dtype)

    def contains(self, x):
        if isinstance(x, (list, tuple)):
            x = np.asarray(x)
        if not isinstance(x, np.ndarray) or not np.issubdtype(x.dtype, np.integer):
            return False
        return bool(x.shape == self.shape and np.all(x >= 0) and np.all(x < self.nvec))

    def __repr__(self):
        return f"MultiDiscrete({self.nvec.tolist()})"

    def __eq__(self, other):
        return isinstance(other, MultiDiscrete) and np.array_equal(self.nvec, other.nvec)


class Box(Space):
    """A (possibly unbounded) box in R^shape."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        shape = tuple(shape)
        self.low = np.full(shape, low, dtype=dtype) if np.isscalar(low) else np.asarray(low, dtype)
        self.high = np.full(shape, high, dtype=dtype) if np.isscalar(high) else np.asarray(high, dtype)
        if self.low.shape != shape or self.high.shape != shape:
            raise ValueError(f"Box: low and high must have shape {shape}")
        super().__init__(shape, dtype, seed)

    def sample(self, mask=None):
        low = self.low.astype(np.float64)
        high = self.high.astype(np.float64)
        out = np.empty(self.shape)
        both = np.isfinite(low) & np.isfinite(high)
        lower = np.isfinite(low) & ~np.isfinite(high)
        upper = ~np.isfinite(low) & np.isfinite(high)
        neither = ~np.isfinite(low) & ~np.isfinite(high)
        rng = self.np_random
        out[both] = rng.uniform(low[both], high[both])
        out[lower] = low[lower] + rng.exponential(size=lower.sum())
        out[upper] = high[upper] - rng.exponential(size=upper.sum())
        out[neither] = rng.normal(size=neither.sum())
        return out.astype(self.dtype)

    def contains(self, x):
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (TypeError, ValueError):
                return False
        return bool(
            np.can_cast(x.dtype, self.dtype)
            and x.shape == self.shape
            and np.all(x >= self.low)
            and np.all(x <= self.high)
        )

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (
            isinstance(other, Box)
            and self.shape == other.shape
            and self.dtype == other.dtype
            and np.array_equal(self.low, other.low)
            and np.array_equal(self.high, other.high)
        )
