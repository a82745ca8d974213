"""A base's client distances, computed once and shared (docs/model.md section 9, "Graph and
distances"; rule compute_distances).

The planner's routes (rule plan_routes, the route budget) and the campaign's sorties (rule
plan_sorties, the sortie budget, never larger:
:func:`~dronego.fleet.reconnaissance.sortie_budget_m`) are problems on the same land graph
and the same road cells. :func:`base_distances` builds the land graph at the larger budget
and the distance matrix of its road cells within reach
(:func:`~dronego.routes.graph.client_distances`, in decimetres rounded up, the solver's
units); :func:`select_clients` takes the submatrix of a problem's clients from it. The
clients of a smaller budget (2 D(c) <= B) are a subset, their distances flyable upper bounds
on the larger budget's graph, exact up to the exact radius, so the routes priced with them
fly within the budget on that graph.

The artefact (results/plans/distances/{base}.npz, :func:`write_distances`) holds the base's
cells, the matrix and what they were computed from; :meth:`BaseDistances.check` refuses one
computed for another base, budget, exact radius or field.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dronego.data.field import Field
from dronego.errors import InputDataError
from dronego.files import StrPath, atomic_path
from dronego.routes.graph import LandGraph, client_distances, land_graph

#: Distances go to the solver in decimetres (rounded up, so a route the solver accepts is never
#: longer than the budget when flown).
DISTANCE_SCALE = 10.0

#: The artefact's format version: a file of another version is refused.
FORMAT_VERSION = 1


def graph_digest(graph: LandGraph, cell_m: float) -> str:
    """SHA-256 (hex) of what the land graph is built from: its cells (flat field indices), the
    field's width, their elevation (m) and the cell size (m)."""
    digest = hashlib.sha256()
    digest.update(np.ascontiguousarray(graph.cells, dtype=np.int64).tobytes())
    digest.update(np.ascontiguousarray(graph.elevation, dtype=np.float64).tobytes())
    digest.update(np.array([graph.field_width, cell_m], dtype=np.float64).tobytes())
    return digest.hexdigest()


def reach_nodes(graph: LandGraph, budget_m: float) -> np.ndarray:
    """The base's node, then the road cells (importance > 0) other than the base with an
    over-land round trip 2 D(c) within ``budget_m`` metres (graph nodes, in graph order)."""
    reach = 2 * graph.from_base <= budget_m
    clients = np.flatnonzero((graph.importance > 0) & reach)
    clients = clients[clients != graph.base]
    return np.concatenate([[graph.base], clients]).astype(np.int64)


@dataclass(frozen=True)
class BaseDistances:
    """A base's client distances: ``cells`` (flat field indices, the base first, then its road
    cells within reach of ``budget_m`` metres), ``distance`` (their over-land distances in
    decimetres, rounded up; int32), computed on the land graph of ``origin`` (row, col) at
    ``budget_m`` with ``exact_radius_m`` (m) in ``compute_s`` seconds; ``digest``:
    :func:`graph_digest` of that graph."""

    base: int
    origin: tuple[int, int]
    budget_m: float
    exact_radius_m: float
    cell_m: float
    digest: str
    cells: np.ndarray
    distance: np.ndarray
    compute_s: float

    def check(
        self, base: int, origin: tuple[int, int], budget_m: float, exact_radius_m: float
    ) -> None:
        """Raise :class:`InputDataError` unless these distances serve ``base`` at ``origin``
        for routes of at most ``budget_m`` metres with ``exact_radius_m``."""
        wanted = f"base {base} at row {origin[0]}, column {origin[1]}"
        have = f"base {self.base} at row {self.origin[0]}, column {self.origin[1]}"
        if (base, tuple(origin)) != (self.base, tuple(self.origin)):
            raise InputDataError(f"the distances are those of {have}, not of {wanted}")
        if budget_m > self.budget_m * (1 + 1e-12):
            raise InputDataError(
                f"the distances of {have} were computed for routes of at most "
                f"{self.budget_m:.0f} m, shorter than the {budget_m:.0f} m asked for "
                "(rerun rule compute_distances)"
            )
        if exact_radius_m != self.exact_radius_m:
            raise InputDataError(
                f"the distances of {have} are exact up to {self.exact_radius_m:g} m, not the "
                f"{exact_radius_m:g} m of planner.exact_radius_m (rerun rule compute_distances)"
            )


def base_distances(
    field: Field, base: int, origin: tuple[int, int], budget_m: float, exact_radius_m: float
) -> tuple[BaseDistances, LandGraph]:
    """The distances of ``base`` at ``origin`` (row, col) for routes of at most ``budget_m``
    metres, exact up to ``exact_radius_m``, and the land graph they were computed on."""
    start = time.perf_counter()
    graph = land_graph(field, origin, budget_m)
    nodes = reach_nodes(graph, budget_m)
    cell_m = float(field.grid.cell_size)
    metres = client_distances(graph, nodes, exact_radius_m, cell_m)
    distance = np.ceil(metres * DISTANCE_SCALE)
    if distance.size and not distance.max() < np.iinfo(np.int32).max:
        raise InputDataError(f"base {base}: a client distance does not fit int32 decimetres")
    distances = BaseDistances(
        base=int(base),
        origin=(int(origin[0]), int(origin[1])),
        budget_m=float(budget_m),
        exact_radius_m=float(exact_radius_m),
        cell_m=cell_m,
        digest=graph_digest(graph, cell_m),
        cells=graph.cells[nodes].astype(np.int64),
        distance=distance.astype(np.int32),
        compute_s=time.perf_counter() - start,
    )
    return distances, graph


def select_clients(distances: BaseDistances, graph: LandGraph, nodes: np.ndarray) -> np.ndarray:
    """The distance matrix (decimetres, int64) of ``nodes`` (graph nodes of ``graph``, the
    land graph the distances were computed on; the base first) from ``distances``. Raises
    :class:`InputDataError` when the graph is another one (another field) or a node is not
    among the distances' cells."""
    if graph_digest(graph, distances.cell_m) != distances.digest:
        raise InputDataError(
            f"the distances of base {distances.base} were computed on another field (its land "
            "graph differs: rerun rule compute_distances)"
        )
    cells = graph.cells[np.asarray(nodes, dtype=np.int64)]
    index = np.searchsorted(distances.cells[1:], cells) + 1
    index[0] = 0
    found = (index < len(distances.cells)) & (
        distances.cells[np.minimum(index, len(distances.cells) - 1)] == cells
    )
    if cells[0] != distances.cells[0] or not found.all():
        missing = int(np.count_nonzero(~found))
        raise InputDataError(
            f"{missing} road cells within reach of base {distances.base} are not in its "
            "distances (another field's roads: rerun rule compute_distances)"
        )
    return distances.distance[np.ix_(index, index)].astype(np.int64)


def write_distances(distances: BaseDistances, path: StrPath) -> None:
    """Write ``distances`` to ``path``: an uncompressed NumPy .npz (module docstring)."""
    with atomic_path(path) as tmp, open(tmp, "wb") as out:
        np.savez(
            out,
            version=np.int64(FORMAT_VERSION),
            base=np.int64(distances.base),
            origin=np.array(distances.origin, dtype=np.int64),
            budget_m=np.float64(distances.budget_m),
            exact_radius_m=np.float64(distances.exact_radius_m),
            cell_m=np.float64(distances.cell_m),
            distance_scale=np.float64(DISTANCE_SCALE),
            digest=np.str_(distances.digest),
            compute_s=np.float64(distances.compute_s),
            cells=distances.cells,
            distance=distances.distance,
        )


def read_distances(path: StrPath) -> BaseDistances:
    """The distances :func:`write_distances` wrote to ``path``; raises
    :class:`InputDataError` on a file of another format."""
    try:
        with np.load(Path(path), allow_pickle=False) as data:
            version = int(data["version"])
            if version != FORMAT_VERSION or float(data["distance_scale"]) != DISTANCE_SCALE:
                raise InputDataError(
                    f"{path}: distances of format {version}, not {FORMAT_VERSION} "
                    "(rerun rule compute_distances)"
                )
            origin = data["origin"]
            return BaseDistances(
                base=int(data["base"]),
                origin=(int(origin[0]), int(origin[1])),
                budget_m=float(data["budget_m"]),
                exact_radius_m=float(data["exact_radius_m"]),
                cell_m=float(data["cell_m"]),
                digest=str(data["digest"]),
                cells=data["cells"].astype(np.int64),
                distance=data["distance"],
                compute_s=float(data["compute_s"]),
            )
    except (OSError, KeyError, ValueError) as error:
        raise InputDataError(f"{path}: not a distances file ({error})") from error
