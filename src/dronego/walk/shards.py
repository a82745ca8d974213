"""Walker indices of a shard. Kept apart from the walk kernel and its heavy imports (numba,
geopandas), because the Snakefile imports it: every Snakemake start, including the two inside
each cluster job, pays for what this module imports."""

from __future__ import annotations

import numpy as np

from dronego.errors import ConfigError


def shard_walkers(shard: int, walkers_per_base: int, walkers_per_shard: int) -> np.ndarray:
    """Global walker indices of one shard: [shard * per_shard, min((shard + 1) * per_shard, N))."""
    start = shard * walkers_per_shard
    if shard < 0 or start >= walkers_per_base:
        raise ConfigError(
            f"shard {shard} does not exist: {walkers_per_base} walkers in shards of "
            f"{walkers_per_shard}"
        )
    return np.arange(start, min(start + walkers_per_shard, walkers_per_base), dtype=np.int64)
