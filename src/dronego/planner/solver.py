"""The planner's solver (docs/model.md section 9): PyVRP's iterated local search from a given
start with a precomputed neighbourhood (:func:`solve`), and the callbacks that keep its best
solutions and log its progress while it works (:class:`Recorder`)."""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence

import pyvrp
from pyvrp.search import LocalSearch, PerturbationManager

log = logging.getLogger(__name__)

#: Distances go to the solver in decimetres (rounded up, so a route the solver accepts is never
#: longer than the budget when flown: :data:`~dronego.planner.distances.DISTANCE_SCALE`) and
#: prizes in 1e-5 importance units: one unit of importance outweighs 10 km of flight, so the
#: solver maximises importance within the budget and uses length only to break ties.
PRIZE_SCALE = 100_000.0


def solve(
    data: pyvrp.ProblemData,
    stop,
    seed: int,
    params: pyvrp.SolveParams,
    initial: pyvrp.Solution,
    neighbours: dict,
) -> pyvrp.Result:
    """:func:`pyvrp.solve` (PyVRP 0.14) from ``initial``, with the granular ``neighbours``
    given instead of computed: the same search, without recomputing the neighbourhood for
    each problem of a base."""
    rng = pyvrp.RandomNumberGenerator(seed=seed)
    search = LocalSearch(data, rng, neighbours, PerturbationManager(params.perturbation))
    for operator in params.operators:
        if operator.supports(data):
            search.add_operator(operator(data))
    penalties = pyvrp.PenaltyManager(params.penalty.midpoint_penalties(data), params.penalty)
    ils = pyvrp.IteratedLocalSearch(data, penalties, search, initial, params.ils)
    return ils.run(stop, False, False, params.display_interval)


#: The longest the solver's log stays silent (s of solver time).
PROGRESS_LOG_S = 10.0


class Recorder(pyvrp.IteratedLocalSearchCallbacks):
    """Keeps every new best solution with its solver time, and logs the solver's progress: the
    best solution's claimed coverage (its prize, in importance) at each progress checkpoint
    (``checkpoints``, s) and :data:`PROGRESS_LOG_S` seconds after the last line, and the end."""

    def __init__(self, label: str = "", checkpoints: Sequence[float] = ()) -> None:
        self.start = time.perf_counter()
        self.best: list[tuple[float, pyvrp.Solution]] = []
        self.label = label
        self._checkpoints = sorted(set(float(t) for t in checkpoints if t > 0))
        self._next = 0
        self._logged_s = 0.0
        self._iterations = 0

    def on_start(self, ils) -> None:
        self.start = time.perf_counter()
        self._logged_s = 0.0

    def on_best(self, best: pyvrp.Solution) -> None:
        self.best.append((time.perf_counter() - self.start, best))

    def on_iteration(self, curr, cand, best, cost_evaluator) -> None:
        self._iterations += 1
        now = time.perf_counter() - self.start
        passed = False
        while self._next < len(self._checkpoints) and self._checkpoints[self._next] <= now:
            self._next, passed = self._next + 1, True
        if passed or now - self._logged_s >= PROGRESS_LOG_S:
            self._log(now, best)

    def on_end(self, result) -> None:
        log.info(
            "%ssolver done: %d iterations in %.1f s, best claims %.1f",
            self.label,
            result.num_iterations,
            result.runtime,
            result.best.prizes() / PRIZE_SCALE,
        )

    def _log(self, now: float, best: pyvrp.Solution) -> None:
        self._logged_s = now
        log.info(
            "%ssolver at %.1f s (%d iterations): best claims %.1f, %d routes, %d visits",
            self.label,
            now,
            self._iterations,
            best.prizes() / PRIZE_SCALE,
            best.num_routes(),
            best.num_clients(),
        )
