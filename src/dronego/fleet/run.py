"""The bases' entry point (docs/model.md section 5), with explicit paths: the bases of a field,
its destinations and their cargo-bay plans (rule cluster_bases).

The figure (results/bases/bases.png) is drawn by the caller from what :func:`run_bases`
returns, with :func:`dronego.plots.fleet.plot_bases`: ``plots`` sits above ``fleet`` in the
layers of docs/architecture.md, so ``fleet`` does not import it."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from dronego.data.destinations import destinations_on
from dronego.data.field import Field, read_field
from dronego.files import StrPath, atomic_path
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.base_tables import bases_layers, bases_table, layouts_table
from dronego.fleet.bases import BaseLayout, choose_bases, tight_text, unreachable_text
from dronego.fleet.loads import range_speeds_kmh, reach_options
from dronego.fleet.selection import select_fleet
from dronego.fleet.tables import RANGE_MODELS, Fleet

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BasesOutputs:
    """Where the bases are written: bases.csv (one row per base), base_destinations.csv (each
    destination's base, margins and status), bases_by_k.csv (every k tried) and the
    GeoPackage with the layers ``bases`` and ``destinations`` (EPSG:4326)."""

    bases: StrPath
    assignment: StrPath
    by_k: StrPath
    gpkg: StrPath

    @classmethod
    def in_folder(cls, folder: StrPath) -> BasesOutputs:
        """The workflow's names (results/bases/) in ``folder``."""
        folder = Path(folder)
        return cls(
            bases=folder / "bases.csv",
            assignment=folder / "base_destinations.csv",
            by_k=folder / "bases_by_k.csv",
            gpkg=folder / "bases.gpkg",
        )


@dataclass(frozen=True)
class BasesRun:
    """What :func:`run_bases` computed: the field, the destinations located on it (x, y in
    the grid CRS, m; row, col), the chosen layout, the bases' table as written (before
    rounding) and the road cells sampled as k-means points."""

    field: Field
    destinations: pd.DataFrame
    chosen: BaseLayout
    bases: pd.DataFrame
    sample: pd.DataFrame


def usable_splits(splits: pd.DataFrame, settings: BaseSettings) -> pd.DataFrame:
    """The load splits (results/fleet/load_splits.csv) a delivery may fly: all of them, or
    only one sortie per day's demand without ``settings.split_loads``."""
    return splits if settings.split_loads else splits[splits["sorties"] == 1]


def reach_by_model(splits: pd.DataFrame, fleet: Fleet, settings: BaseSettings) -> dict:
    """Range model -> reach table of the load ``splits`` (results/fleet/load_splits.csv) at
    the ranges' speed, with the delivery reserve (:func:`dronego.fleet.loads.reach_options`);
    without ``settings.split_loads`` only the one-sortie plans."""
    splits = usable_splits(splits, settings)
    speeds = range_speeds_kmh(fleet, settings.max_speed_ms)
    return {
        model: reach_options(
            splits, fleet, settings.mdc_factor, speeds, model, settings.reserve_share
        )
        for model in RANGE_MODELS
    }


def run_bases(
    field_path: StrPath,
    destinations_path: StrPath,
    plans_path: StrPath,
    settings: BaseSettings,
    outputs: BasesOutputs,
    splits_path: StrPath | None = None,
    fleet: Fleet | None = None,
) -> BasesRun:
    """Place the bases (:func:`~dronego.fleet.bases.choose_bases`) on the field GeoTIFF at
    ``field_path`` for the destinations CSV at ``destinations_path`` and the cargo-bay plans
    of results/fleet/cargo_bays.csv (``plans_path``), warn of destinations out of reach or
    with tight margins (below ``settings.tight_margin_km`` km), and write ``outputs``: the
    three CSVs rounded to 4 decimals and the GeoPackage. With ``splits_path``
    (results/fleet/load_splits.csv) and the ``fleet`` tables, reach is judged by the load
    splits (:func:`reach_by_model`) instead of one sortie per day's demand."""
    field = read_field(field_path)
    destinations = destinations_on(field, destinations_path)
    chosen, layouts, sample = choose_bases(
        field=field,
        destinations=destinations,
        plans=pd.read_csv(plans_path),
        settings=settings,
        reach=None
        if splits_path is None or fleet is None
        else reach_by_model(pd.read_csv(splits_path), fleet, settings),
    )
    if chosen.unreachable:
        log.warning(
            "k=%d leaves %d destination(s) out of reach under the %s model (total shortfall "
            "%.2f km): %s",
            chosen.k,
            len(chosen.unreachable),
            settings.range_model,
            chosen.total_shortfall_km,
            unreachable_text(chosen),
        )
    if chosen.assignment["tight"].any():
        log.warning(
            "k=%d: tight reach margins (below %g km) under the %s model: %s",
            chosen.k,
            settings.tight_margin_km,
            settings.range_model,
            tight_text(chosen),
        )
    assignment = chosen.assignment
    bases = bases_table(chosen)
    by_k = layouts_table(layouts, chosen)
    for path, table in (
        (outputs.bases, bases),
        (outputs.assignment, assignment),
        (outputs.by_k, by_k),
    ):
        with atomic_path(path) as tmp:
            table.round(4).to_csv(tmp, index=False)
    points, dest_points = bases_layers(bases, destinations, assignment)
    with atomic_path(outputs.gpkg) as tmp:
        points.to_file(tmp, layer="bases", driver="GPKG")
        dest_points.to_file(tmp, layer="destinations", driver="GPKG")
    log.info("k=%d bases at %s", chosen.k, by_k.loc[by_k["chosen"], "bases"].iloc[0])
    return BasesRun(field, destinations, chosen, bases, sample)


def paper_fleet(
    bases: pd.DataFrame,
    assignment: pd.DataFrame,
    splits: pd.DataFrame,
    fleet: Fleet,
    settings: BaseSettings,
    spares_factor: int,
    tethered_per_base: int,
) -> pd.DataFrame:
    """The drones of every base the paper's way (docs/model.md section 5,
    :func:`~dronego.fleet.selection.select_fleet`): each base's delivery drone (bases.csv)
    and the reconnaissance drone, ``spares_factor`` times, and the tethered drones, with the
    delivery reach judged by the load ``splits`` (load_splits.csv) under the range model."""
    reach = reach_by_model(splits, fleet, settings)[settings.range_model]
    return select_fleet(
        assignment,
        bases,
        reach,
        fleet,
        settings.range_model,
        spares_factor,
        tethered_per_base,
        settings.tight_margin_km,
    )
