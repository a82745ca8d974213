"""Python interface of the walk engine: settings, validation and result tables."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numba
import numpy as np
import pandas as pd

from dronego.data.field import Field
from dronego.errors import ConfigError, InputDataError
from dronego.routes.columns import WALK_COLUMNS
from dronego.walk import kernel
from dronego.walk.lattice import FieldArrays, FieldTables, prepare_tables
from dronego.walk.rng import draw_parameters
from dronego.walk.steps import feature_count

NEIGHBOUR_RULES = (4, 8, 12)
GAMMA_DISTANCES = ("travelled", "radial")


def lognormal_moments(mean: float, variance: float) -> tuple[float, float]:
    """mu and sigma of the normal whose exponential has the given mean and variance."""
    sigma2 = math.log1p(variance / mean**2)
    return math.log(mean) - sigma2 / 2, math.sqrt(sigma2)


@dataclass(frozen=True)
class WalkSettings:
    """One experiment's walk settings.

    ``model``: ``preliminary`` (fixed alpha, beta) or ``modified`` (lognormal per
    walker; ``alpha``/``beta`` are then (mean, variance) of the variable).
    ``K``: neighbour rule 4, 8 or 12; ``decay``: lambda, the factor applied to a
    walker's importance of a cell it moves into; ``mfd_m``: max flight distance (m);
    ``gamma_distance``: ``travelled`` (s) or ``radial`` (straight distance to home);
    ``max_proposals``: proposals before a walker is ``stalled``.
    """

    model: str
    alpha: float | tuple[float, float]
    beta: float | tuple[float, float]
    K: int
    decay: float
    mfd_m: float
    gamma_distance: str = "travelled"
    max_proposals: int = 100_000

    @classmethod
    def from_config(
        cls, experiment: Mapping[str, Any], walks: Mapping[str, Any], mfd_m: float, name: str = ""
    ) -> WalkSettings:
        """Settings of ``walks.experiments.<name>`` with the shared ``walks`` keys."""

        def moment(key):
            value = experiment[key]
            if experiment["model"] == "modified":
                if not isinstance(value, Mapping):
                    raise ConfigError(
                        f"config key walks.experiments.{name}.{key}: the modified "
                        "model needs {mean, variance}"
                    )
                return (float(value["mean"]), float(value["variance"]))
            if isinstance(value, Mapping):
                raise ConfigError(
                    f"config key walks.experiments.{name}.{key}: the preliminary "
                    "model needs a number"
                )
            return float(value)

        settings = cls(
            model=experiment["model"],
            alpha=moment("alpha"),
            beta=moment("beta"),
            K=int(experiment["K"]),
            decay=float(experiment["decay"]),
            mfd_m=mfd_m,
            gamma_distance=walks["gamma_distance"],
            max_proposals=int(walks["max_proposals"]),
        )
        settings.validate(prefix=f"walks.experiments.{name}")
        return settings

    def validate(self, prefix: str = "walks") -> None:
        """Raise :class:`ConfigError` naming the key of a bad setting."""
        if self.K not in NEIGHBOUR_RULES:
            raise ConfigError(f"config key {prefix}.K: {self.K} is not one of {NEIGHBOUR_RULES}")
        if not self.mfd_m > 0:
            raise ConfigError(
                f"config key walks.mfd_km: the max flight distance must be > 0, "
                f"got {self.mfd_m / 1000:g} km"
            )
        if not 0 < self.decay <= 1:
            raise ConfigError(f"config key {prefix}.decay: {self.decay} is not in (0, 1]")
        if self.gamma_distance not in GAMMA_DISTANCES:
            raise ConfigError(
                f"config key walks.gamma_distance: {self.gamma_distance!r} is not "
                f"one of {GAMMA_DISTANCES}"
            )
        if self.max_proposals < 1:
            raise ConfigError("config key walks.max_proposals: must be at least 1")
        if self.model == "modified":
            for key, (mean, variance) in (("alpha", self.alpha), ("beta", self.beta)):
                if not mean > 0:
                    raise ConfigError(f"config key {prefix}.{key}.mean: {mean} is not > 0")
                if not variance >= 0:
                    raise ConfigError(f"config key {prefix}.{key}.variance: {variance} is negative")
        elif self.model != "preliminary":
            raise ConfigError(
                f"config key {prefix}.model: {self.model!r} is not 'preliminary' or 'modified'"
            )

    def parameter_laws(self) -> tuple[bool, float, float, float, float]:
        """(lognormal, alpha loc, alpha scale, beta loc, beta scale) for the kernel."""
        if self.model == "modified":
            a_mu, a_sigma = lognormal_moments(*self.alpha)
            b_mu, b_sigma = lognormal_moments(*self.beta)
            return True, a_mu, a_sigma, b_mu, b_sigma
        return False, float(self.alpha), 0.0, float(self.beta), 0.0


@dataclass
class WalkResult:
    """Per-walker table and routes (flat cell indices, CSR: ``offsets`` into ``cells``)."""

    table: pd.DataFrame
    offsets: np.ndarray
    cells: np.ndarray

    def route(self, i: int) -> np.ndarray:
        """Flat cell indices (row * width + col) of walker row ``i``, origin first."""
        return self.cells[self.offsets[i] : self.offsets[i + 1]]


def check_origin(field: Field, row: int, col: int, name: str = "base") -> int:
    """Flat index of a walk origin; a cell outside the grid, in a no-fly zone or at sea is an
    error naming it."""
    if not (0 <= row < field.grid.height and 0 <= col < field.grid.width):
        raise InputDataError(f"{name} at row {row}, column {col} lies outside the field grid")
    if field.no_fly[row, col] == 1:
        raise InputDataError(f"{name} at row {row}, column {col} lies in a no-fly zone")
    if field.land[row, col] != 1:
        raise InputDataError(f"{name} at row {row}, column {col} lies on a sea cell")
    return int(row) * field.grid.width + int(col)


def importance_classes(field: Field) -> tuple[np.ndarray, np.ndarray]:
    """The distinct importance values of the land cells (float64) and each cell's index into
    them (uint8; 0 on sea). The kernel stores importance as such classes."""
    values, index = kernel.importance_classes(
        np.ascontiguousarray(field.importance), np.ascontiguousarray(field.land), 254
    )
    if len(values) == 0 and (field.land == 1).any():
        raise InputDataError(
            "the field has more than 254 distinct importance values; the walk engine supports "
            "at most 254 (importance is a weight per road class)"
        )
    if len(values) == 0:
        values, index = np.zeros(1), np.zeros(field.land.shape, dtype=np.uint8)
    return values, index


def _kernel_tables(field: Field, origin: tuple[int, int], settings: WalkSettings) -> FieldTables:
    """The kernel's lattice of ``field`` for walks from ``origin`` (row, col) under
    ``settings`` (its MFD and decay)."""
    class_values, road_class = importance_classes(field)
    arrays = FieldArrays(
        # 2 on no-fly cells: no move enters one (land 0 there) nor flies over one (K12)
        land=np.ascontiguousarray(np.where(field.no_fly == 1, 2, field.land), dtype=np.uint8),
        road_class=road_class,
        class_values=class_values,
        elevation=np.ascontiguousarray(field.elevation, dtype=np.float32),
        cell=float(field.grid.cell_size),
        origin_row=int(origin[0]),
        origin_col=int(origin[1]),
    )
    return prepare_tables(arrays, float(settings.mfd_m), float(settings.decay))


def _walk_params(field: Field, settings: WalkSettings, seed: int) -> kernel.WalkParams:
    """The kernel's settings shared by all walkers of a run."""
    return kernel.WalkParams(
        seed=int(seed),
        n_offsets=int(settings.K),
        cell=float(field.grid.cell_size),
        mfd=float(settings.mfd_m),
        radial=settings.gamma_distance == "radial",
        max_proposals=int(settings.max_proposals),
    )


def simulate(
    field: Field,
    origin: tuple[int, int],
    settings: WalkSettings,
    walkers: np.ndarray,
    seed: int,
    threads: int | None = None,
    origin_name: str = "base",
    network: Network | None = None,
    mix: float = 0.0,
) -> WalkResult:
    """Run the walkers with global indices ``walkers`` from ``origin`` (row, col).

    Results depend only on (seed, walker index), not on how walkers are grouped or on
    ``threads`` (default: numba's default thread count). With a ``network`` and ``mix``
    in (0, 1], moves are proposed from (1 - mix) uniform + mix the network's distribution
    (docs/model.md section 7); its inputs are those of :func:`replay`.
    """
    settings.validate()
    check_origin(field, *origin, name=origin_name)
    weights = _network_weights(network, mix, settings.K)
    walkers = np.ascontiguousarray(walkers, dtype=np.int64)
    lognormal, a_loc, a_scale, b_loc, b_scale = settings.parameter_laws()
    alphas, betas = draw_parameters(walkers, seed, lognormal, a_loc, a_scale, b_loc, b_scale)
    max_length = math.ceil(settings.mfd_m / field.grid.cell_size) + 2
    previous = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(threads)
    try:
        n_chunks = max(1, min(len(walkers), numba.get_num_threads()))
        out = kernel.run_walkers(
            _kernel_tables(field, origin, settings),
            _walk_params(field, settings, seed),
            weights,
            walkers,
            alphas,
            betas,
            max_length,
            n_chunks,
        )
    finally:
        numba.set_num_threads(previous)
    offsets, cells = kernel.compact_routes(out.routes, out.length)
    table = pd.DataFrame(
        {
            "walker": walkers,
            "alpha": alphas,
            "beta": betas,
            "outcome": pd.Categorical.from_codes(out.outcome, categories=list(kernel.OUTCOMES)),
            "moves": out.moves,
            "proposals": out.proposals,
            "distance_m": out.distance,
            "coverage": out.coverage,
        },
        columns=list(WALK_COLUMNS),
    )
    return WalkResult(table, offsets, cells)


class Network(Protocol):
    """Weights of an Elman network: h_t = tanh(U x_t + W h_{t-1} + b), moves ~ softmax(V h_t
    + c) over the feasible ones."""

    U: np.ndarray
    W: np.ndarray
    b: np.ndarray
    V: np.ndarray
    c: np.ndarray


def _network_weights(network: Network | None, mix: float, K: int) -> kernel.NetworkWeights:
    """The kernel's network bundle; zero-size arrays and mix 0 without a network."""
    if network is None:
        empty = np.zeros((0, 0))
        return kernel.NetworkWeights(empty, empty, np.zeros(0), empty, np.zeros(0), mix=0.0)
    if not 0.0 < mix <= 1.0:
        raise ConfigError(f"config key learning.mix: {mix} is not in (0, 1]")
    inputs = int(feature_count(K))
    U, W, b, V, c = (
        np.ascontiguousarray(a, dtype=np.float64)
        for a in (network.U, network.W, network.b, network.V, network.c)
    )
    hidden = U.shape[0]
    if U.shape != (hidden, inputs) or W.shape != (hidden, hidden) or b.shape != (hidden,):
        raise InputDataError(
            f"the network's input weights are {U.shape}, recurrent {W.shape}, bias {b.shape}; "
            f"K = {K} needs ({hidden}, {inputs}), ({hidden}, {hidden}) and ({hidden},)"
        )
    if V.shape != (K, hidden) or c.shape != (K,):
        raise InputDataError(
            f"the network's output weights are {V.shape} and {c.shape}; K = {K} needs "
            f"({K}, {hidden}) and ({K},)"
        )
    return kernel.NetworkWeights(U, W, b, V, c, mix=float(mix))


@dataclass
class Steps:
    """Training data of routes: per step the network ``inputs``, the ``feasible`` moves and
    the ``move`` made (index into the K offsets); route i's steps are
    ``index[i]:index[i + 1]``; ``distance_m`` of each route, recomputed."""

    inputs: np.ndarray
    feasible: np.ndarray
    move: np.ndarray
    index: np.ndarray
    distance_m: np.ndarray

    def sequences(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """(inputs, feasible, move) of each route."""
        return [
            (self.inputs[a:b], self.feasible[a:b], self.move[a:b])
            for a, b in zip(self.index[:-1], self.index[1:], strict=True)
        ]


def replay(
    field: Field,
    origin: tuple[int, int],
    settings: WalkSettings,
    routes: list[np.ndarray],
) -> Steps:
    """Walk ``routes`` (flat cell indices, origin first) again and record, at every state,
    the inputs the engine's network sees there (the walker's importance of each candidate,
    the previous move, the offset and distance from home over MFD / 2, s / MFD), which
    moves were feasible and which one the route took."""
    check_origin(field, *origin)
    lengths = np.array([len(r) for r in routes], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    cells = (
        np.concatenate([np.asarray(r, dtype=np.int64) for r in routes])
        if routes
        else np.zeros(0, dtype=np.int64)
    )
    try:
        tables = _kernel_tables(field, origin, settings)
        out = kernel.replay_routes(tables, _walk_params(field, settings, 0), offsets, cells)
    except ValueError as error:
        raise InputDataError(f"cannot replay the routes with K = {settings.K}: {error}") from None
    return Steps(*out)


def write_walks(result: WalkResult, path: str | os.PathLike[str], **columns: Any) -> None:
    """Write a shard as Parquet: the per-walker table plus ``route`` (list of flat cell
    indices), with constant ``columns`` (e.g. base, experiment) added, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from dronego.files import atomic_path

    table = result.table.assign(**columns)
    arrow = pa.Table.from_pandas(table, preserve_index=False)
    routes = pa.ListArray.from_arrays(
        pa.array(result.offsets.astype(np.int32)), pa.array(result.cells.astype(np.int32))
    )
    arrow = arrow.append_column("route", routes)
    with atomic_path(path) as tmp:
        pq.write_table(arrow, tmp, compression="zstd")
