"""Planning a base's reconnaissance routes (docs/model.md section 9).

The routes of n drones from one base are a team orienteering problem on the walk's field:
road cells within reach are optional clients whose prize is their importance, distances are
over-land 3-D shortest paths (:mod:`dronego.routes.graph`), every route at most the budget
MFD * (1 - reserve share). PyVRP's iterated local search solves it as a prize-collecting VRP,
started from the best flown of several road-following loops filled by cheapest insertion
(:mod:`dronego.planner.construct`). The solution is flown along the shortest paths between the
visited cells, so the route visits every cell on the way: its length and coverage are measured
again on the field (coverage counts the importance of the distinct cells of all routes once).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pyvrp
from pyvrp.search import compute_neighbours
from pyvrp.stop import MaxIterations, MaxRuntime

from dronego.data.field import Field
from dronego.errors import ConfigError
from dronego.fleet.reconnaissance import route_budget_m
from dronego.fleet.tables import Fleet
from dronego.planner.construct import branch_loop, insertion_routes, road_tree, turn_loops
from dronego.planner.distances import DISTANCE_SCALE, BaseDistances, reach_nodes, select_clients
from dronego.planner.solver import PRIZE_SCALE, Recorder, solve
from dronego.routes.graph import LandGraph, client_distances, land_graph, shortest_paths

log = logging.getLogger(__name__)

#: The least share of a problem's time limit the solver gets when the limit bounds the start
#: too (``plan_routes(start_in_limit=True)``), however long the start took.
MIN_SOLVER_SHARE = 0.1


@dataclass(frozen=True)
class PlannerSettings:
    """Settings of the planner (config ``planner.*``).

    ``budget_m``: the longest route (m), MFD * (1 - reserve share); ``time_limit_s``: solver
    time (s) of a problem (:func:`plan_base` shares a base's between its problems);
    ``iteration_limit``: solver iterations per problem (None: no limit; with it, a run is
    deterministic); ``seed``: the solver's random seed;
    ``exact_radius_m``: distances up to this are exact, longer ones flyable upper bounds;
    ``progress_s``: solver times (s) at which the best solution so far is measured;
    ``thetas``: how strongly the starting loops follow roads (0: shortest paths, towards 1:
    roads only); ``turns``: turning points drawn per road-following loop; ``loops``: the
    best of these loops per theta that are filled and flown as candidate starts (the best
    flown is kept); ``routes``: routes a base flies at once (``planner.routes``; None: one
    per reconnaissance drone of results/fleet/fleet.csv,
    :func:`dronego.fleet.reconnaissance.base_drones`).
    """

    budget_m: float
    time_limit_s: float = 60.0
    iteration_limit: int | None = None
    seed: int = 0
    exact_radius_m: float = 3000.0
    progress_s: tuple[float, ...] = (5.0, 10.0, 15.0, 20.0, 30.0, 40.0)
    thetas: tuple[float, ...] = (0.7, 0.9, 0.97, 0.99)
    turns: int = 60
    loops: int = 5
    routes: int | None = None

    @classmethod
    def from_config(
        cls,
        planner: Mapping[str, Any],
        mfd_km: float | None,
        fleet: Fleet,
        seed: int,
        **overrides: Any,
    ) -> PlannerSettings:
        """Validated settings from the config's ``planner`` keys, ``walks.mfd_km`` (null: the
        reconnaissance drone's MFD), the fleet and ``seed``.

        The budget is :func:`dronego.fleet.reconnaissance.route_budget_m` (``reserve_share``)
        unless ``overrides`` gives ``budget_m`` (the campaign's sortie budget);
        ``exact_radius_m`` and ``routes`` are read here; ``time_limit_s``, ``iteration_limit`` and
        ``progress_s`` too unless ``overrides`` gives them (the campaign's pools, a benchmark's
        limit), as it may give ``thetas``, ``turns`` and ``loops``; ``planner`` needs only the keys
        read."""
        readers = {
            "time_limit_s": float,
            "iteration_limit": lambda value: value,
            "progress_s": lambda value: tuple(float(t) for t in value),
        }
        values = {key: read(planner[key]) for key, read in readers.items() if key not in overrides}
        if "budget_m" not in overrides:
            values["budget_m"] = route_budget_m(mfd_km, fleet, planner["reserve_share"])
        settings = cls(
            seed=int(seed),
            exact_radius_m=float(planner["exact_radius_m"]),
            routes=None if planner["routes"] is None else int(planner["routes"]),
            **values,
            **overrides,
        )
        settings.validate()
        return settings

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if not self.budget_m > 0:
            raise ConfigError(
                f"the planner's route budget must be > 0 m, got {self.budget_m:g} m "
                "(walks.mfd_km or the reconnaissance drone's MFD, planner.reserve_share)"
            )
        if not self.time_limit_s > 0:
            raise ConfigError(f"config key planner.time_limit_s: {self.time_limit_s} is not > 0")
        if self.iteration_limit is not None and self.iteration_limit < 1:
            raise ConfigError(
                f"config key planner.iteration_limit: {self.iteration_limit} is not >= 1"
            )
        if not self.exact_radius_m > 0:
            raise ConfigError(
                f"config key planner.exact_radius_m: {self.exact_radius_m} is not > 0"
            )


@dataclass
class Prepared:
    """One base's problem data: the land graph, the client nodes (the base first), their
    integer distance matrix (dm) and prizes, and the preparation time (s)."""

    graph: LandGraph
    nodes: np.ndarray
    distance: np.ndarray
    prize: np.ndarray
    cell_m: float
    budget_m: float
    prepare_s: float
    #: The solver's granular neighbourhood of the clients (PyVRP's compute_neighbours),
    #: computed at the first solve and kept for the next ones: it depends on the clients and
    #: their distances, not on the number of routes (seconds for thousands of clients).
    neighbours: dict | None = None

    @property
    def clients(self) -> int:
        return len(self.nodes) - 1


@dataclass
class PlannedSet:
    """The routes of one problem (n routes from one base), flown and measured on the field.

    ``routes``: flat cell indices, base first and last; ``distance_m`` and ``coverage``: each
    route's 3-D length (m) and its own coverage; ``set_coverage``: importance of the union of
    the routes' cells; ``claimed``: the solver's objective, the importance of the cells it
    chose to visit; ``start_coverage``: the set coverage of the starting solution;
    ``progress``: (solver time s, set coverage, claimed) of the best solution at the start
    (0 s), at each checkpoint before the solver stopped and when it stopped;
    ``iterations`` and ``wall_s``: the solver's. Times (s) of its phases: ``start_s``, the
    starting solution (built, flown and measured); ``solve_s``, the solver (its
    ``wall_s``) with its set-up (the granular neighbourhood at a base's first solve);
    ``measure_s``, flying and measuring the best solution and the progress checkpoints.
    """

    routes: list[np.ndarray]
    distance_m: list[float]
    coverage: list[float]
    set_coverage: float
    claimed: float
    start_coverage: float
    iterations: int
    wall_s: float
    progress: list[tuple[float, float, float]] = field(default_factory=list)
    visits: list[list[int]] = field(default_factory=list)
    time_limit_s: float = float("nan")
    start_s: float = float("nan")
    solve_s: float = float("nan")
    measure_s: float = float("nan")


def prepare(
    field_: Field,
    origin: tuple[int, int],
    settings: PlannerSettings,
    distances: BaseDistances | None = None,
) -> Prepared:
    """The land graph around ``origin`` (row, col), the road cells within reach (over-land
    round trip within the budget) as clients, and their distances: computed here, or taken
    from ``distances`` (rule compute_distances, :mod:`dronego.planner.distances`; its
    budget may be larger than the settings', whose clients are then a subset), in which case
    the land graph is that of the distances' budget."""
    settings.validate()
    start = time.perf_counter()
    if distances is None:
        graph = land_graph(field_, origin, settings.budget_m)
        nodes = reach_nodes(graph, settings.budget_m)
        metres = client_distances(graph, nodes, settings.exact_radius_m, field_.grid.cell_size)
        distance = np.ceil(metres * DISTANCE_SCALE).astype(np.int64)
    else:
        distances.check(distances.base, origin, settings.budget_m, settings.exact_radius_m)
        graph = land_graph(field_, origin, distances.budget_m)
        nodes = reach_nodes(graph, settings.budget_m)
        distance = select_clients(distances, graph, nodes)
    prize = np.rint(graph.importance[nodes] * PRIZE_SCALE).astype(np.int64)
    prize[0] = 0
    return Prepared(
        graph=graph,
        nodes=nodes,
        distance=distance,
        prize=prize,
        cell_m=float(field_.grid.cell_size),
        budget_m=settings.budget_m,
        prepare_s=time.perf_counter() - start,
    )


def _problem_data(prepared: Prepared, routes: int) -> pyvrp.ProblemData:
    cells = prepared.graph.cells[prepared.nodes]
    rows, cols = np.divmod(cells, prepared.graph.field_width)
    locations = [pyvrp.Location(x=int(c), y=int(-r)) for r, c in zip(rows, cols, strict=True)]
    clients = [
        pyvrp.Client(location=i, prize=int(prepared.prize[i]), required=False)
        for i in range(1, len(prepared.nodes))
    ]
    vehicle = pyvrp.VehicleType(
        num_available=routes,
        max_distance=math.floor(prepared.budget_m * DISTANCE_SCALE),
    )
    return pyvrp.ProblemData(
        locations,
        clients,
        [pyvrp.Depot(location=0)],
        [vehicle],
        [prepared.distance],
        [np.zeros_like(prepared.distance)],
    )


def _visits(solution: pyvrp.Solution) -> list[list[int]]:
    """Client location indices of each non-empty route of a solution."""
    return [
        [activity.idx + 1 for activity in route if activity.is_client()]
        for route in solution.routes()
    ]


def starting_visits(
    prepared: Prepared,
    routes: int,
    settings: PlannerSettings,
    given: Sequence[Sequence[int]] = (),
) -> list[list[int]]:
    """The starting solution (client location indices per route), built route after route on
    the importance the previous routes left (the cells they fly over): the ``given`` routes
    first (e.g. the best single route when planning the fleet), extended by cheapest
    insertion; then, for each other route, the best flown of its candidate starts
    (:func:`_candidate_starts`)."""
    graph = prepared.graph
    left = np.zeros_like(graph.importance)
    left[prepared.nodes[1:]] = graph.importance[prepared.nodes[1:]]
    budget = math.floor(prepared.budget_m * DISTANCE_SCALE)
    taken = np.zeros(len(prepared.nodes), dtype=bool)
    taken[0] = True
    starts: list[list[int]] = []
    for visits in list(given)[:routes]:
        visits = np.array([int(v) for v in visits if not taken[v]], dtype=np.int64)
        visits = _trim(prepared, visits, budget)
        (filled,) = insertion_routes(
            prepared.distance, prepared.prize, budget, [visits], np.flatnonzero(taken)
        )
        starts.append(_accept(prepared, filled, taken, left))
    rng = np.random.default_rng(settings.seed)
    for _ in range(routes - len(starts)):
        best, best_coverage = np.zeros(0, dtype=np.int64), -1.0
        best_path = None
        for visits in _candidate_starts(prepared, settings, left, rng):
            visits = _trim(prepared, visits[~taken[visits]], budget)
            (filled,) = insertion_routes(
                prepared.distance, prepared.prize, budget, [visits], np.flatnonzero(taken)
            )
            path, length = fly(prepared, filled)
            coverage = float(left[np.unique(path)].sum()) if length <= prepared.budget_m else -1
            if coverage > best_coverage:
                best, best_coverage, best_path = filled, coverage, path
        starts.append(_accept(prepared, best, taken, left, best_path))
    return starts


def _accept(
    prepared: Prepared,
    visits: np.ndarray,
    taken: np.ndarray,
    left: np.ndarray,
    path: np.ndarray | None = None,
) -> list[int]:
    """Take a route's clients and clear the importance of the cells it flies over (``path``:
    the route flown through them, when already flown)."""
    taken[visits] = True
    left[fly(prepared, visits)[0] if path is None else path] = 0.0
    return [int(v) for v in visits]


def _candidate_starts(
    prepared: Prepared, settings: PlannerSettings, left: np.ndarray, rng: np.random.Generator
) -> list[np.ndarray]:
    """A route's candidate starts (client location indices in visiting order) on the
    importance ``left``: no visit (cheapest insertion from the base alone) and, for each of
    ``settings.thetas``, the road cells of the road-following loops
    (:func:`~dronego.planner.construct.branch_loop` and the ``settings.loops`` best of
    :func:`~dronego.planner.construct.turn_loops`)."""
    graph = prepared.graph
    location = np.full(graph.graph.shape[0], -1, dtype=np.int64)
    location[prepared.nodes] = np.arange(len(prepared.nodes))
    link_m = prepared.distance / DISTANCE_SCALE
    candidates = [np.zeros(0, dtype=np.int64)]
    for theta in settings.thetas:
        tree = road_tree(graph, left, theta)
        loops = [branch_loop(graph, tree, settings.budget_m, left, prepared.nodes, link_m)]
        loops += turn_loops(
            graph, tree, settings.budget_m, left, settings.turns, rng, settings.loops
        )
        for loop, _ in loops:
            cells = np.asarray(loop, dtype=np.int64)
            cells = cells[(location[cells] > 0) & (left[cells] > 0)]
            _, first = np.unique(cells, return_index=True)
            candidates.append(location[cells[np.sort(first)]])
    return candidates


def _matrix_length(distance: np.ndarray, visits: np.ndarray) -> int:
    stops = np.concatenate([[0], visits, [0]]).astype(np.int64)
    return int(distance[stops[:-1], stops[1:]].sum())


def _trim(prepared: Prepared, visits: np.ndarray, budget: int) -> np.ndarray:
    """Drop visits, least prize per metre saved first, until the route's length in the
    solver's distances fits the budget. A loop fits when flown, but between two of its road
    cells far apart the solver's distance may be a longer upper bound."""
    visits = np.asarray(visits, dtype=np.int64)
    distance = prepared.distance
    while len(visits) and _matrix_length(distance, visits) > budget:
        stops = np.concatenate([[0], visits, [0]])
        saved = (
            distance[stops[:-2], stops[1:-1]]
            + distance[stops[1:-1], stops[2:]]
            - distance[stops[:-2], stops[2:]]
        )
        worst = int(np.argmin(prepared.prize[visits] / np.maximum(saved, 1)))
        visits = np.delete(visits, worst)
    return visits


def fly(prepared: Prepared, visits: Sequence[int]) -> tuple[np.ndarray, float]:
    """The route flown through ``visits`` (client location indices) along over-land shortest
    paths, base to base: graph nodes and 3-D length (m)."""
    stops = np.array([0, *visits, 0], dtype=np.int64)
    # The matrix holds the length of a flyable path, so the shortest lies within it.
    limits = prepared.distance[stops[:-1], stops[1:]] / DISTANCE_SCALE + 1.0
    nodes = prepared.nodes[stops]
    legs, lengths = shortest_paths(prepared.graph, nodes[:-1], nodes[1:], limits)
    path = np.concatenate([[prepared.graph.base], *(leg[1:] for leg in legs)])
    return path.astype(np.int64), float(lengths.sum())


def trivial_route(graph: LandGraph, budget_m: float) -> tuple[np.ndarray, float] | None:
    """The shortest route there is: out to the base's nearest land neighbour and back (graph
    nodes, 3-D length in m), or None when it is longer than ``budget_m`` metres. It films the
    base cell (and that neighbour), what every route films: the plan of a base with no road
    cell within reach, whose bounds are the base's importance."""
    row = slice(graph.graph.indptr[graph.base], graph.graph.indptr[graph.base + 1])
    neighbours, steps = graph.graph.indices[row], graph.graph.data[row]
    if len(steps) == 0 or 2 * float(steps.min()) > budget_m:
        return None
    nearest = int(neighbours[np.argmin(steps)])
    return np.array([graph.base, nearest, graph.base], dtype=np.int64), 2 * float(steps.min())


def _measure(
    prepared: Prepared, routes: list[list[int]]
) -> tuple[list[np.ndarray], list[float], list[float], float]:
    """Fly every route; drop visits from a route until it is within the budget. Returns the
    routes (graph nodes), lengths (m), own coverages and the set coverage. When no route
    visits a client (none within reach), the plan is the :func:`trivial_route`. The set
    coverage counts the base cell, filmed at take-off, even when no route fits at all, as the
    bounds (:mod:`dronego.planner.bound`) do."""
    importance = prepared.graph.importance
    flown, lengths, own = [], [], []
    for visits in routes:
        visits = list(visits)
        path, length = fly(prepared, visits)
        while length > prepared.budget_m and visits:
            visits.pop(int(np.argmin(prepared.prize[visits])))
            path, length = fly(prepared, visits)
        if len(path) < 2:
            continue
        flown.append(path)
        lengths.append(length)
        own.append(float(importance[np.unique(path)].sum()))
    trivial = None if flown else trivial_route(prepared.graph, prepared.budget_m)
    if trivial is not None:
        flown, lengths = [trivial[0]], [trivial[1]]
        own = [float(importance[np.unique(trivial[0])].sum())]
    union = np.unique(np.concatenate([[prepared.graph.base], *flown]).astype(np.int64))
    return flown, lengths, own, float(importance[union].sum())


def plan_routes(
    prepared: Prepared,
    routes: int,
    settings: PlannerSettings,
    given: Sequence[Sequence[int]] = (),
    start_in_limit: bool = False,
) -> PlannedSet:
    """Plan ``routes`` routes from the base of ``prepared`` (see the module docstring),
    starting from the ``given`` routes' visits (e.g. ``PlannedSet.visits`` of the single
    route) and road-following loops for the rest.

    ``start_in_limit``: ``settings.time_limit_s`` bounds the search as a whole, the building of
    the start and the solver's set-up included; the solver gets what they leave, at least
    :data:`MIN_SOLVER_SHARE` of the limit (:func:`plan_base` does this). Otherwise the limit
    is the solver's alone. An iteration limit is not affected."""
    if routes < 1:
        raise ConfigError(f"config key planner.routes: {routes} routes is not >= 1")
    label = f"{routes} route{'s' if routes > 1 else ''}: "
    began = time.perf_counter()
    data = _problem_data(prepared, routes)
    start_visits = [v for v in starting_visits(prepared, routes, settings, given) if v]
    importance = prepared.graph.importance
    *_, start_coverage = _measure(prepared, start_visits)
    start_claim = float(importance[prepared.nodes[[v for r in start_visits for v in r]]].sum())
    start_s = time.perf_counter() - began
    log.info(
        "%sstart built in %.1f s: coverage %.1f (claims %.1f), %d visits",
        label,
        start_s,
        start_coverage,
        start_claim,
        sum(len(v) for v in start_visits),
    )
    initial = pyvrp.Solution(data, [pyvrp.Route(data, [v - 1 for v in r], 0) for r in start_visits])
    # the measured start is the initial solution's unless that is the empty one
    measured: tuple[object, float, float] = (initial, start_coverage, start_claim)
    if not initial.is_feasible():
        initial = pyvrp.Solution(data, [])
        measured = (None, math.nan, math.nan)
    began = time.perf_counter()
    recorder = Recorder(label, settings.progress_s)
    params = pyvrp.SolveParams(ils=pyvrp.IteratedLocalSearchParams(callbacks=recorder))
    if prepared.neighbours is None:
        prepared.neighbours = compute_neighbours(data, params.neighbourhood)
    if settings.iteration_limit is not None:
        stop = MaxIterations(settings.iteration_limit)
    elif start_in_limit:
        spent = start_s + time.perf_counter() - began
        left = max(settings.time_limit_s - spent, MIN_SOLVER_SHARE * settings.time_limit_s)
        log.info("%ssolver gets %.1f s of the %.1f s limit", label, left, settings.time_limit_s)
        stop = MaxRuntime(left)
    else:
        stop = MaxRuntime(settings.time_limit_s)
    result = solve(data, stop, settings.seed, params, initial, prepared.neighbours)
    solve_s = time.perf_counter() - began
    began = time.perf_counter()
    best = result.best if result.best.is_feasible() else initial
    flown, lengths, own, union = _measure(prepared, _visits(best))
    if union < start_coverage and _visits(initial) == start_visits:
        # The solver counts the clients it visits, the flown route every cell on the way: its
        # best can film less than the start it came from, which is then kept.
        best = initial
        flown, lengths, own, union = _measure(prepared, _visits(best))
    claimed = float(importance[prepared.nodes[[v for r in _visits(best) for v in r]]].sum())
    progress = [(0.0, start_coverage, start_claim)]
    # a checkpoint whose best solution is the one measured before is not flown again
    for checkpoint in sorted(set(settings.progress_s)):
        if not 0 < checkpoint < result.runtime:
            continue
        found = [s for t, s in recorder.best if t <= checkpoint] or [initial]
        if found[-1] is not measured[0]:
            visits = _visits(found[-1])
            *_, cover = _measure(prepared, visits)
            chosen = [v for r in visits for v in r]
            measured = (found[-1], cover, float(importance[prepared.nodes[chosen]].sum()))
        progress.append((float(checkpoint), measured[1], measured[2]))
    progress.append((float(result.runtime), union, claimed))
    measure_s = time.perf_counter() - began
    cells = [prepared.graph.cells[p] for p in flown]
    order = np.argsort([-c for c in own], kind="stable")
    return PlannedSet(
        routes=[cells[i] for i in order],
        distance_m=[lengths[i] for i in order],
        coverage=[own[i] for i in order],
        set_coverage=union,
        claimed=claimed,
        start_coverage=start_coverage,
        iterations=int(result.num_iterations),
        wall_s=float(result.runtime),
        progress=progress,
        visits=_visits(best),
        time_limit_s=settings.time_limit_s,
        start_s=start_s,
        solve_s=solve_s,
        measure_s=measure_s,
    )


def plan_base(
    prepared: Prepared, fleet_routes: int, settings: PlannerSettings
) -> dict[str, PlannedSet]:
    """A base's two problems: ``single`` (one route) and ``fleet`` (``fleet_routes`` routes,
    started from the single route's visits; the same set when ``fleet_routes`` is 1).

    ``settings.time_limit_s`` is the search time of the base, the starts included
    (``start_in_limit``): the problems share it in proportion to their routes (1 : n; with
    n = 2, a third and two thirds). An iteration limit applies to each problem."""
    if fleet_routes == 1:
        single = plan_routes(prepared, 1, settings, start_in_limit=True)
        return {"single": single, "fleet": single}
    share = settings.time_limit_s / (1 + fleet_routes)
    single = plan_routes(prepared, 1, replace(settings, time_limit_s=share), start_in_limit=True)
    fleet = plan_routes(
        prepared,
        fleet_routes,
        replace(settings, time_limit_s=share * fleet_routes),
        given=single.visits,
        start_in_limit=True,
    )
    return {"single": single, "fleet": fleet}
