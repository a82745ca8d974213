"""The delivery stage's entry point (docs/model.md section 13, rule plan_deliveries), with
explicit paths: every base's delivery paths as flown, the day's sorties split to reach, the
schedule over the campaign's horizon, the surge capacity and stock, and the flight plans."""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import pandas as pd

from dronego.data.destinations import destinations_on
from dronego.data.field import read_field
from dronego.data.no_fly import read_no_fly
from dronego.delivery.plans import RECORD_COLUMNS, delivery_plans, plan_file
from dronego.delivery.schedule import (
    DeliverySortie,
    delivery_days,
    delivery_windows,
    schedule_deliveries,
)
from dronego.delivery.settings import DeliverySettings
from dronego.delivery.summary import summary_table
from dronego.delivery.trips import Path as FlownPath
from dronego.delivery.trips import Shortfall, base_sorties
from dronego.errors import InputDataError
from dronego.export.missions import PlanBuilder
from dronego.files import StrPath, atomic_path, write_geojson, write_json
from dronego.fleet.bases import geodesic_km
from dronego.fleet.loads import range_speeds_kmh
from dronego.fleet.run import reach_by_model, usable_splits
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.routes.flown import FlownPaths

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class DeliveryOutputs:
    """Where the delivery stage writes (results/delivery/): the schedule and summary (CSV),
    the paths (GeoJSON, KML) and the folder of QGroundControl plans with plans.csv."""

    schedule: StrPath
    summary: StrPath
    geojson: StrPath
    kml: StrPath
    missions: StrPath


def flying_delivery_drones(fleet_table: pd.DataFrame, base: int, spares_factor: int) -> int:
    """The delivery drones of ``base`` that fly (results/fleet/fleet.csv): its delivery row's
    ``flying`` drones for the delivery role (a row serving several roles counts for each in
    equal parts; without a ``flying`` column, its count divided by ``fleet.spares_factor``),
    at least 1; 0 without one."""
    rows = fleet_table[(fleet_table["base"] == base) & fleet_table["role"].str.contains("delivery")]
    if rows.empty:
        return 0
    r = rows.iloc[0]
    flying = float(r["flying"]) if "flying" in r.index else float(r["count"]) / spares_factor
    return max(1, round(flying / (str(r["role"]).count("+") + 1)))


def base_paths(
    field, base: pd.Series, mine: pd.DataFrame, settings: DeliverySettings
) -> tuple[dict[str, FlownPath], dict[str, object]]:
    """The path of ``base`` (its row of bases.csv) to each of its destinations (``mine``: rows
    of base_destinations.csv with row, col, lon, lat): the
    :class:`~dronego.delivery.trips.Path` and the flight track out
    (:class:`~dronego.routes.flown.FlownPaths`). Under ``delivery.path: straight`` the range
    is checked on the geodesic, the plans still fly the path."""
    width = field.grid.width
    start = int(base["row"]) * width + int(base["col"])
    paths, tracks = {}, {}
    for r in mine.itertuples():
        track = FlownPaths(field, int(r.row) * width + int(r.col), settings.missions).track(start)
        km = track.length_m / 1000.0
        reach_km = km
        if settings.reach.path == "straight":
            reach_km = float(geodesic_km(base["lon"], base["lat"], r.lon, r.lat))
        paths[r.destination] = FlownPath(out_km=km, back_km=km, reach_km=reach_km)
        tracks[r.destination] = track
    return paths, tracks


def with_cells(field, destinations_path: StrPath, assignment: pd.DataFrame) -> pd.DataFrame:
    """``assignment`` (base_destinations.csv) with each destination's cell and coordinates
    (row, col, lon, lat) on ``field``, from the destinations CSV (a destination at sea or in a
    no-fly zone is an error naming it)."""
    destinations = destinations_on(field, destinations_path)
    return assignment.merge(
        destinations[["id", "row", "col", "lon", "lat"]], left_on="destination", right_on="id"
    )


def run_deliveries(
    field_path: StrPath,
    bases_path: StrPath,
    assignment_path: StrPath,
    fleet_path: StrPath,
    splits_path: StrPath,
    containers_path: StrPath,
    destinations_path: StrPath,
    fleet: Fleet,
    settings: DeliverySettings,
    outputs: DeliveryOutputs,
    no_fly: StrPath | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Plan every base's deliveries (module docstring) and write ``outputs``. Inputs: the field
    GeoTIFF, results/bases/bases.csv and base_destinations.csv, results/fleet/fleet.csv and
    load_splits.csv, results/containers/containers.csv, the destinations CSV (located on the
    field: a destination in a no-fly zone is an error naming it), the fleet tables, and the
    no-fly zones' file (fenced in the plans). Returns the schedule and the summary."""
    started = time.perf_counter()
    field = read_field(field_path)
    bases = pd.read_csv(bases_path)
    assignment = with_cells(field, destinations_path, pd.read_csv(assignment_path))
    containers = pd.read_csv(containers_path).set_index("base")
    schedule, summary, planned = schedule_bases(
        field,
        bases,
        assignment,
        pd.read_csv(fleet_path),
        pd.read_csv(splits_path),
        fleet,
        settings,
        {int(b): float(containers.loc[b, "supporting_days"]) for b in containers.index},
    )
    types = planned.types
    zones = read_no_fly(no_fly) if no_fly else None
    builder = PlanBuilder(field, settings.missions, zones)
    pairs = schedule[["base", "destination"]].drop_duplicates()
    plans, records, kml, plan_table = delivery_plans(
        builder,
        pairs,
        {},
        {b: settings.missions.speed_ms(fleet.drones.loc[t, "speed_kmh"]) for b, t in types.items()},
        types,
        tracks={(b, d): planned.tracks[b][d] for b, d in pairs.itertuples(index=False)},
    )
    write_outputs(outputs, schedule, summary, plans, records, kml, plan_table)
    log.info(
        "%d delivery sorties over %d day(s) at %d base(s); %d plans; %.1f s",
        len(schedule),
        summary["day"].nunique(),
        len(planned.sorties),
        len(plans),
        time.perf_counter() - started,
    )
    return schedule, summary


def schedule_bases(
    field,
    bases: pd.DataFrame,
    assignment: pd.DataFrame,
    fleet_table: pd.DataFrame,
    splits: pd.DataFrame,
    fleet: Fleet,
    settings: DeliverySettings,
    supporting_days: Mapping[int, float],
) -> tuple[pd.DataFrame, pd.DataFrame, PlannedBases]:
    """Every base's deliveries over the horizon, in memory (:func:`plan_bases`, the
    shortfalls reported, :func:`~dronego.delivery.schedule.schedule_deliveries` and
    :func:`~dronego.delivery.summary.summary_table`): the schedule (with each sortie's
    ``drone_type``), the summary per (base, day) with the stock of ``supporting_days``
    (base -> days, the container's) and what :func:`plan_bases` found."""
    planned = plan_bases(field, bases, assignment, fleet_table, splits, fleet, settings)
    sorties, shortfalls, drones, types = (
        planned.sorties,
        planned.shortfalls,
        planned.drones,
        planned.types,
    )
    report_shortfalls(shortfalls, settings.on_shortfall)
    schedule_settings = settings.schedule
    windows = delivery_windows(
        settings.windows,
        schedule_settings.clock,
        schedule_settings.hours,
        schedule_settings.windows,
        settings.bbox,
    )
    days = delivery_days(schedule_settings.clock, schedule_settings.hours, windows)
    schedule = schedule_deliveries(
        sorties,
        drones,
        days,
        settings.unload_min,
        schedule_settings.turnaround_min,
        schedule_settings.clock,
    )
    schedule.insert(
        schedule.columns.get_loc("drone") + 1, "drone_type", schedule["base"].map(types)
    )
    summary = summary_table(
        schedule,
        days,
        sorties,
        {b: drones[b] for b in types},
        types,
        planned.shared,
        shortfalls,
        {b: supporting_days[b] for b in types if b in supporting_days},
        schedule_settings.clock.start if schedule_settings.clock else None,
        settings.unload_min,
        schedule_settings.turnaround_min,
    )
    return schedule, summary, planned


@dataclass
class PlannedBases:
    """What :func:`plan_bases` found per base: its day's delivery sorties (with their plans'
    names; only bases with some), the destinations no split reaches, its flying delivery
    drones, their type, whether that type is also its reconnaissance drone, and the flight
    track out to each destination."""

    sorties: dict[int, list[DeliverySortie]]
    shortfalls: dict[int, list[Shortfall]]
    drones: dict[int, int]
    types: dict[int, str]
    shared: dict[int, bool]
    tracks: dict[int, dict[str, object]]


def plan_bases(
    field,
    bases: pd.DataFrame,
    assignment: pd.DataFrame,
    fleet_table: pd.DataFrame,
    splits: pd.DataFrame,
    fleet: Fleet,
    settings: DeliverySettings,
) -> PlannedBases:
    """Every base's paths as flown (:func:`base_paths`) and its day's sorties split to reach
    (:func:`dronego.delivery.trips.base_sorties`), from bases.csv, base_destinations.csv with
    the destinations' cells (``assignment``), fleet.csv and load_splits.csv; a base without a
    delivery drone or destination plans none."""
    reach = reach_by_model(splits, fleet, settings.reach)[settings.reach.range_model]
    splits = usable_splits(splits, settings.reach)
    range_speeds = range_speeds_kmh(fleet, settings.reach.max_speed_ms)
    recon = reconnaissance_drone(fleet)
    out = PlannedBases({}, {}, {}, {}, {}, {})
    for base in [int(b) for b in bases["base"]]:
        mine = assignment[assignment["base"] == base]
        drone = str(mine["delivery_drone"].iloc[0]) if len(mine) else ""
        out.drones[base] = flying_delivery_drones(fleet_table, base, settings.spares_factor)
        if not len(mine) or not drone or drone == "nan" or out.drones[base] == 0:
            continue
        out.types[base], out.shared[base] = drone, drone == recon
        t0 = time.perf_counter()
        row = bases.set_index("base").loc[base].copy()
        paths, out.tracks[base] = base_paths(field, row, mine, settings)
        speed = settings.speed_kmh(float(fleet.drones.loc[drone, "speed_kmh"]))
        own, out.shortfalls[base] = base_sorties(
            base, mine, paths, splits, reach, fleet,
            k=settings.reach.mdc_factor, range_speed_kmh=float(range_speeds[drone]),
            plan_speed_kmh=speed, range_model=settings.reach.range_model,
            reserve=settings.reach.reserve_share,
        )  # fmt: skip
        if own:
            out.sorties[base] = [
                replace(
                    s,
                    out_plan=plan_file(base, s.destination, "out"),
                    back_plan=plan_file(base, s.destination, "back"),
                )
                for s in own
            ]
        for d, p in paths.items():
            log.info(
                "base %d -> %s: %.2f km as flown (straight %.2f km), %d sortie(s) of drone %s",
                base,
                d,
                p.out_km,
                float(mine.loc[mine["destination"] == d, "straight_km"].iloc[0])
                if "straight_km" in mine.columns
                else float("nan"),
                sum(s.destination == d for s in own),
                drone,
            )
        log.info("base %d: paths and sorties in %.2f s", base, time.perf_counter() - t0)
    return out


def report_shortfalls(shortfalls: dict[int, list[Shortfall]], on_shortfall: str) -> None:
    """Warn of every delivery no split brings within range (``warn``) or stop the run naming
    the destination, the path km and the range km (``error``)."""
    for base, items in shortfalls.items():
        for s in items:
            text = (
                f"base {base}: {s.destination} is out of reach of drone {s.drone} as flown: "
                f"path {s.path_km:.2f} km, range {s.range_km:.2f} km (short by "
                f"{s.shortfall_km:.2f} km); its deliveries are left out of the schedule"
            )
            if on_shortfall == "error":
                raise InputDataError(text + " (config key delivery.on_shortfall: error)")
            log.warning("%s", text)


def write_outputs(
    outputs: DeliveryOutputs,
    schedule: pd.DataFrame,
    summary: pd.DataFrame,
    plans: dict,
    records: list,
    kml: str,
    plan_table: pd.DataFrame,
) -> None:
    """Write the delivery stage's files: the plans first (each was checked when made), then
    the paths and the tables."""
    out = Path(outputs.missions)
    out.mkdir(parents=True, exist_ok=True)
    for name, plan in plans.items():
        write_json(out / name, plan)
    with atomic_path(out / "plans.csv") as tmp:
        plan_table.round(4).to_csv(tmp, index=False)
    import geopandas as gpd

    columns = [*RECORD_COLUMNS, "geometry"]
    write_geojson(
        gpd.GeoDataFrame(records, columns=columns, geometry="geometry", crs="EPSG:4326"),
        outputs.geojson,
    )
    with atomic_path(outputs.kml) as tmp:
        tmp.write_text(kml)
    with atomic_path(outputs.schedule) as tmp:
        schedule.round(4).to_csv(tmp, index=False)
    with atomic_path(outputs.summary) as tmp:
        summary.round(4).to_csv(tmp, index=False)
