"""The planner benchmark's arithmetic (``python -m dronego.bench planner`` and
``... planner-scale``): the best-known coverages to beat, the spread of a figure over runs,
the share of a base's time spent outside the solver, and the memory of the dense distance
matrices as a function of the clients."""

from __future__ import annotations

import math
import os
import statistics
from collections.abc import Sequence

#: Best-known coverage (importance units) of each problem at the Puerto Rico default run's
#: bases 1 / 2 / 3 (routes of at most 52.67 km, 100 m cells). Source: issue 22's
#: measurements. ``single``: the best single route known (base 1: EA4OP, Kobeaga et al. 2018,
#: 300 s, best seed; base 2: the planner; base 3: PyVRP warm-started from another constructive
#: solution, 60 s). ``fleet``: today's two-route sets (the planner of the reproducible run,
#: rounded), the figures a better planner must beat.
BEST_KNOWN: dict[str, dict[int, float]] = {
    "single": {1: 514.3, 2: 680.8, 3: 938.0},
    "fleet": {1: 909.0, 2: 1203.0, 3: 1647.0},
}


def best_known(problem: str, base: int) -> float:
    """The best-known coverage of ``problem`` (``single`` or ``fleet``) at ``base`` from
    :data:`BEST_KNOWN`; NaN where none is known (another region, another base)."""
    return BEST_KNOWN.get(problem, {}).get(int(base), math.nan)


def against_best(coverage: float, best: float) -> float:
    """``coverage`` as a share of the best known (1.0: equal; NaN when none is known)."""
    if not best > 0:
        return math.nan
    return coverage / best


def overhead_share(base_wall_s: float, solver_s: Sequence[float]) -> float:
    """Time of a base spent outside the solver over the solver's time: (``base_wall_s``, the
    base's wall time in seconds, minus the sum of its problems' solver seconds ``solver_s``)
    divided by that sum. Issue 22's target: at most 0.25 on an idle machine."""
    solver = float(sum(solver_s))
    if not solver > 0:
        return math.nan
    return (base_wall_s - solver) / solver


def spread(values: Sequence[float]) -> tuple[float, float, float]:
    """(min, median, max) of a figure over runs, NaNs left out (all NaN: NaNs)."""
    kept = [float(v) for v in values if not math.isnan(float(v))]
    if not kept:
        return (math.nan, math.nan, math.nan)
    return (min(kept), statistics.median(kept), max(kept))


def format_spread(values: Sequence[float], digits: int = 1) -> str:
    """A figure over runs: the value alone for one run, else ``median [min, max]``."""
    low, mid, high = spread(values)
    if len(values) == 1 or math.isnan(mid):
        return f"{mid:.{digits}f}"
    return f"{mid:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def machine_load() -> str:
    """The machine's load averages (1, 5, 15 min) and cores, for printing beside timings."""
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} / {five:.2f} / {fifteen:.2f} on {os.cpu_count()} cores"


#: Bytes per client pair of each dense (n x n, n = clients + the base) matrix the planner
#: holds, in the order they are made (src/dronego/routes/graph.py, src/dronego/planner/plan.py,
#: PyVRP 0.14's ProblemData): the exact distances within the radius and the combined metres
#: (float64 each, in ``client_distances``); the decimetre conversion's two float64
#: temporaries and the int64 decimetres (``prepare``; the metres are freed when it returns);
#: the zero durations (int64) and PyVRP's own copies of the distances and durations (int64
#: each, ``_problem_data``); the starting loops' float metres (``starting_visits``).
DENSE_BYTES: dict[str, int] = {
    "client_distances: exact within radius (float64)": 8,
    "client_distances: combined metres (float64)": 8,
    "prepare: decimetre temporaries (2 x float64)": 16,
    "Prepared.distance (int64 dm)": 8,
    "_problem_data: zero durations (int64)": 8,
    "ProblemData: distances + durations (2 x int64)": 16,
    "starting_visits: link metres (float64)": 8,
}

#: Bytes per client pair alive at once at each stage, from :data:`DENSE_BYTES`: during
#: ``client_distances`` (its two float64 matrices), the conversion in ``prepare`` (metres and
#: two temporaries), building the ProblemData (decimetres, zero durations, PyVRP's two
#: copies) and the start of the search (decimetres, PyVRP's copies, link metres).
STAGE_BYTES: dict[str, int] = {
    "distances": 16,
    "decimetres": 24,
    "problem data": 32,
    "search": 32,
}


def dense_peak_bytes(clients: int) -> float:
    """Peak bytes of the dense client matrices for ``clients`` clients (the base added):
    the largest of :data:`STAGE_BYTES` times (clients + 1) squared. It leaves out what does not
    grow with the pairs (field, land graph, lattice) and PyVRP's neighbourhood."""
    n = int(clients) + 1
    return float(max(STAGE_BYTES.values())) * n * n


def clients_fitting(memory_bytes: float) -> int:
    """The most clients whose dense matrices (:func:`dense_peak_bytes`) fit ``memory_bytes``."""
    n = math.isqrt(int(memory_bytes // max(STAGE_BYTES.values())))
    return max(0, n - 1)
