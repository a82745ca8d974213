"""Random numbers of the walk kernel: one xoshiro256** stream per walker.

Each walker draws from its own stream, seeded by splitmix64 from (seed, walker index), so a
walker's route depends on nothing else: not the shard, the thread or the order in which
walkers run. The first two normal draws of a stream set the walker's alpha and beta
(:func:`walker_parameters`); the walk (:mod:`dronego.walk.kernel`) skips them and goes on
from the third.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TWO53 = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def _splitmix64(x):
    z = x + _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31)), x + _GOLDEN


@njit(cache=True, inline="always")
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def seed_state(seed, walker, state):
    """Fill ``state`` (4 x uint64) with the xoshiro256** state of (seed, walker)."""
    x = np.uint64(seed) * np.uint64(0x2545F4914F6CDD1D) ^ np.uint64(walker)
    for i in range(4):
        value, x = _splitmix64(x)
        state[i] = value
    if state[0] == 0 and state[1] == 0 and state[2] == 0 and state[3] == 0:
        state[0] = np.uint64(1)


@njit(cache=True, inline="always")
def next_uniform(state):
    """Next double in [0, 1) of a xoshiro256** stream."""
    result = _rotl(state[1] * np.uint64(5), 7) * np.uint64(9)
    t = state[1] << np.uint64(17)
    state[2] ^= state[0]
    state[3] ^= state[1]
    state[1] ^= state[2]
    state[0] ^= state[3]
    state[2] ^= t
    state[3] = _rotl(state[3], 45)
    return float(np.int64(result >> np.uint64(11))) * _TWO53


@njit(cache=True, inline="always")
def next_normal(state):
    """Standard normal draw (Box-Muller, one of the pair)."""
    u1 = 1.0 - next_uniform(state)  # (0, 1]
    u2 = next_uniform(state)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


@njit(cache=True)
def walker_parameters(seed, walker, lognormal, a_loc, a_scale, b_loc, b_scale):
    """(alpha, beta) of one walker: fixed (``a_loc``, ``b_loc``) or lognormal with the
    underlying normal's mu = loc and sigma = scale, from the walker's stream."""
    state = np.empty(4, dtype=np.uint64)
    seed_state(seed, walker, state)
    z_alpha = next_normal(state)
    z_beta = next_normal(state)
    if lognormal:
        return np.exp(a_loc + a_scale * z_alpha), np.exp(b_loc + b_scale * z_beta)
    return a_loc, b_loc


@njit(cache=True, parallel=True)
def draw_parameters(walkers, seed, lognormal, a_loc, a_scale, b_loc, b_scale):
    """alpha and beta of every walker (see :func:`walker_parameters`)."""
    n = walkers.shape[0]
    alphas = np.empty(n)
    betas = np.empty(n)
    for i in prange(n):
        alphas[i], betas[i] = walker_parameters(
            seed, walkers[i], lognormal, a_loc, a_scale, b_loc, b_scale
        )
    return alphas, betas
