"""The campaign's entry points (docs/model.md section 10), with explicit paths: a base's
candidate sorties (:func:`run_sorties`, rule plan_sorties) and a source's campaign
(:func:`run_campaign`, rule plan_campaign), flown on the drones' timeline shared with the
medical deliveries (section 13). :func:`fly_campaign` is the campaign of given pools, in
memory."""

from __future__ import annotations

import logging
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd

from dronego.campaign.exports import campaign_records, schedule_table, write_campaign_routes
from dronego.campaign.filmed import filmed_before
from dronego.campaign.inputs import CampaignRunSettings, SortieSettings
from dronego.campaign.pools import Pool, PoolFacts, planner_pool, pool_table, read_pool, walk_pool
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.schedule import (
    Busy,
    CampaignSettings,
    busy_intervals,
    coverage_curve,
    hours_to,
    pool_shares,
    schedule_campaign,
)
from dronego.data.field import Field, read_field
from dronego.data.no_fly import read_no_fly
from dronego.errors import InputDataError
from dronego.export.flight import flight_track
from dronego.export.missions import PlanBuilder, kml_document
from dronego.files import StrPath, atomic_path, write_geojson, write_json
from dronego.fleet.reconnaissance import base_drones, base_origin
from dronego.planner.distances import read_distances
from dronego.planner.plan import prepare
from dronego.planner.tables import write_plans
from dronego.routes.tables import read_walks

log = logging.getLogger(__name__)


def run_sorties(
    base: int,
    field_path: StrPath,
    bases_path: StrPath,
    fleet_path: StrPath,
    settings: SortieSettings,
    pool_path: StrPath,
    filmed: Sequence[StrPath] = (),
    distances_path: StrPath | None = None,
    drones: int | None = None,
    given_path: StrPath | None = None,
) -> tuple[pd.DataFrame, Pool, PoolFacts]:
    """Plan the candidate sorties of ``base`` (:func:`plan_pool`) and write them to
    ``pool_path`` (Parquet, the walk shards' format). Inputs: the field GeoTIFF,
    results/bases/bases.csv, results/fleet/fleet.csv (the base's reconnaissance drones;
    ``drones``: so many instead, e.g. a trade-off sweep's largest fleet), the routes of
    ``filmed`` (campaign.filmed: the cells under them count as filmed) and the base's
    distances (results/plans/distances/{base}.npz of rule compute_distances, at the route
    budget: the sorties' clients are a subset; None: computed here) and ``given_path``, a
    pool of the base whose routes start the first sorties (None: none). Returns the pool's
    table, the pool and how it was made."""
    if drones is None:
        drones = base_drones(pd.read_csv(fleet_path), base, settings.planner.routes)
    field = read_field(field_path)
    before = filmed_before(field, filmed).reshape(field.grid.shape) if filmed else None
    origin = base_origin(pd.read_csv(bases_path), base)
    distances = None
    if distances_path is not None:
        distances = read_distances(distances_path)
        distances.check(base, origin, settings.planner.budget_m, settings.planner.exact_radius_m)
    given = read_pool(pd.read_parquet(given_path)).routes if given_path is not None else ()
    table, pool, facts = plan_pool(base, field, origin, drones, settings, before, distances, given)
    write_plans(table, pool.routes, pool_path)
    return table, pool, facts


def plan_pool(
    base: int,
    field: Field,
    origin: tuple[int, int],
    drones: int,
    settings: SortieSettings,
    before: np.ndarray | None = None,
    distances=None,
    given: Sequence[np.ndarray] = (),
) -> tuple[pd.DataFrame, Pool, PoolFacts]:
    """The candidate sorties of ``base`` at ``origin`` (row, col): as many as its ``drones``
    can fly within the flying windows of the horizon, by ``settings.method``, on the road
    importance not filmed yet (``before``: bool cells of the field's shape filmed before,
    None: none), with the base's ``distances`` (None: computed here), the first starting
    from the ``given`` routes (flat field cells). Returns the pool's table
    (:func:`~dronego.campaign.pools.pool_table`), the pool and how it was made."""
    schedule, planner = settings.schedule, settings.planner
    sorties = drones * schedule.sorties_per_drone(planner.budget_m)
    if before is not None:
        log.info(
            "base %d: %d cells (%.1f road importance) filmed before, left out of the pool",
            base,
            int(before.sum()),
            float(field.importance[before].sum()),
        )
        field = replace(field, importance=np.where(before, 0, field.importance))
    prepared = prepare(field, origin, planner, distances)
    log.info(
        "base %d: %d drones, %d sorties of at most %.0f m in the %d flying windows of %g h; "
        "%d road cells within reach; distances in %.1f s; planning them (%s, %g s)",
        base,
        drones,
        sorties,
        planner.budget_m,
        len(schedule.flight_windows()),
        schedule.hours,
        prepared.clients,
        prepared.prepare_s,
        settings.method,
        planner.time_limit_s,
    )
    pool, facts = planner_pool(
        prepared, sorties, planner, field.grid.width * field.grid.height, settings.method, given
    )
    log.info("%s", ", ".join(f"{k} {v}" for k, v in asdict(facts).items()))
    table = pool_table(base, pool, facts, prepared, planner)
    log.info(
        "pool of %d routes covering %.1f of the %.1f road importance within reach",
        len(pool.routes),
        facts.set_coverage,
        float(prepared.graph.importance[prepared.nodes].sum()),
    )
    return table, pool, facts


def min_gains(
    field: Field, scopes: Mapping[str, np.ndarray], bases: Sequence[int], share: float
) -> dict[int, float]:
    """base -> the least new coverage (road importance) a sortie of the base must film to be
    flown: ``share`` (campaign.min_new_share) of the road importance within its reach (the
    scope ``base <b>`` of :func:`~dronego.campaign.reach.campaign_scopes`)."""
    importance = field.importance.ravel().astype(float)
    return {
        int(b): float(share) * float(importance[np.asarray(scopes[f"base {b}"], int)].sum())
        for b in bases
    }


def fly_campaign(
    pools: Mapping[int, Pool],
    drones: Mapping[int, int],
    field: Field,
    origins: Mapping[int, tuple[int, int]],
    settings: CampaignSettings,
    budget_m: float,
    flown_m: Callable[[np.ndarray], float] | None = None,
    before: np.ndarray | None = None,
    busy: Mapping[tuple[int, int], Busy] | None = None,
    min_new_share: float = 0.0,
    scopes: Mapping[str, np.ndarray] | None = None,
) -> tuple[pd.DataFrame, list[np.ndarray], pd.DataFrame]:
    """The campaign of ``drones`` per base flying their base's pool: the schedule, its
    sorties' routes, and the coverage curve of every scope of
    :func:`~dronego.campaign.reach.campaign_scopes` (reach judged with sorties of at most
    ``budget_m`` metres; ``scopes``: those scopes, when already made), with the share all the
    pools' candidates film (``pool_share``). ``flown_m``: a route's flight-plan length (m;
    None: the pool's); ``before``: the cells (bool, flat) filmed before the campaign;
    ``busy``: (base, drone) -> the drone's delivery sorties (take-off, landing, h), which
    the campaign flies around; ``min_new_share``: a sortie filming less than this share of
    its base's reach is not flown (:func:`min_gains`)."""
    importance = field.importance.ravel().astype(float)
    width = field.grid.width
    if scopes is None:
        scopes = campaign_scopes(field, origins, budget_m)
    least = min_gains(field, scopes, sorted(origins), min_new_share) if min_new_share else None
    schedule, routes = schedule_campaign(
        pools, drones, importance, width, settings, flown_m, before, busy, least
    )
    curve = coverage_curve(schedule, routes, importance, width, scopes, before)
    curve["pool_share"] = curve["scope"].map(pool_shares(pools, importance, width, scopes, before))
    return schedule, routes, curve


def flight_lengths(field: Field, missions) -> Callable[[np.ndarray], float]:
    """A route's flight-plan length (m; :func:`~dronego.export.flight.flight_track` with the
    ``missions`` settings), each route measured once."""
    lengths: dict[bytes, float] = {}

    def flown_m(route: np.ndarray) -> float:
        key = np.asarray(route, dtype=np.int64).tobytes()
        if key not in lengths:
            lengths[key] = flight_track(field, route, missions).length_m
        return lengths[key]

    return flown_m


#: Columns the campaign reads from the delivery schedule (results/delivery/schedule.csv).
DELIVERY_NEEDS = ["drone_type", "base", "drone", "takeoff_h", "landing_h"]


def shared_deliveries(path: StrPath | pd.DataFrame, drone: str) -> pd.DataFrame:
    """The delivery sorties of the delivery schedule ``path`` (results/delivery/schedule.csv,
    or the table) flown by drones of type ``drone`` (column ``drone_type``; the
    reconnaissance drone's): those share their drone's timeline with the campaign. Raises
    :class:`InputDataError` naming the file when a column the campaign reads is missing."""
    table = path if isinstance(path, pd.DataFrame) else pd.read_csv(path)
    missing = [c for c in DELIVERY_NEEDS if c not in table.columns]
    if missing:
        name = "the delivery schedule" if isinstance(path, pd.DataFrame) else str(path)
        raise InputDataError(f"{name}: the delivery schedule lacks the columns {missing}")
    return table[table["drone_type"].astype(str) == str(drone)].reset_index(drop=True)


def _log_shared(shared: pd.DataFrame, drones: Mapping[int, int], drone: str) -> None:
    """Log how many delivery sorties fly on the campaign's drones."""
    if shared.empty:
        log.info("no delivery sortie flies a %s, the reconnaissance drone", drone)
        return
    on = shared[shared["drone"] <= shared["base"].map(drones).fillna(0)]
    log.info(
        "%d delivery sorties (%.1f drone-hours) fly %s on %d of the campaign's drones (%s): "
        "the campaign flies in the time they leave; %d fly other %s",
        len(on),
        float((on["landing_h"] - on["takeoff_h"]).sum()),
        drone,
        len(on[["base", "drone"]].drop_duplicates()),
        ", ".join(
            f"base {b} drones {sorted(set(g['drone'].astype(int)))}" for b, g in on.groupby("base")
        )
        or "none",
        len(shared) - len(on),
        drone,
    )


def windows_table(settings: CampaignSettings) -> pd.DataFrame:
    """The flying windows (results/campaign/{source}/windows.csv): ``start_h``, ``end_h``
    (hours since campaign.start) and their local times ``start_local``, ``end_local``."""
    windows = settings.flight_windows()
    return pd.DataFrame(
        {
            "start_h": [float(b) for b, _ in windows],
            "end_h": [float(e) for _, e in windows],
            "start_local": [settings.local(b) for b, _ in windows],
            "end_local": [settings.local(e) for _, e in windows],
        }
    )


def _after(settings: CampaignSettings, hours: float) -> str:
    """Hours from the start with their local time, or past the horizon (NaN)."""
    if hours != hours:
        return f"more than {settings.hours:g} h"
    return f"{hours:.2f} h ({settings.local(hours)})"


@dataclass(frozen=True)
class CampaignOutputs:
    """Where a campaign is written: the schedule and curve (CSV), the sorties with routes
    (Parquet), GeoJSON and KML, a folder of QGroundControl plans, the flying windows and the
    curve of the campaign flown without the deliveries (CSV; None: not written)."""

    schedule: StrPath
    curve: StrPath
    sorties: StrPath
    geojson: StrPath
    kml: StrPath
    missions: StrPath
    windows: StrPath | None = None
    curve_no_deliveries: StrPath | None = None

    @classmethod
    def in_folder(cls, folder: StrPath) -> CampaignOutputs:
        """The workflow's names (results/campaign/{source}/) in ``folder``."""
        folder = Path(folder)
        return cls(
            schedule=folder / "schedule.csv",
            curve=folder / "curve.csv",
            sorties=folder / "sorties.parquet",
            geojson=folder / "sorties.geojson",
            kml=folder / "sorties.kml",
            missions=folder / "missions",
            windows=folder / "windows.csv",
            curve_no_deliveries=folder / "curve_no_deliveries.csv",
        )


def _read_pools(
    source: str,
    candidates: Sequence[StrPath],
    ids: Sequence[int],
    drones: Mapping[int, int],
    budget_m: float,
    walk_experiment: str,
) -> tuple[dict[int, Pool], pd.DataFrame | None]:
    """The candidate sorties of every base (``planner``: the pools of :func:`run_sorties`;
    ``walk``: the feasible walks within ``budget_m`` metres) and the pools' facts (None for
    the walk)."""
    if source == "planner":
        tables = [pd.read_parquet(p) for p in candidates]
        facts = pd.concat([t.drop(columns="route") for t in tables], ignore_index=True)
        pools = {int(t["base"].iloc[0]): read_pool(t) for t in tables if len(t)}
        described = f"the planner's pools ({facts['method'].iloc[0]})"
    else:
        walks = read_walks(candidates, routes=True)
        pools = {b: walk_pool(walks[walks["base"] == b], budget_m) for b in ids}
        facts = None
        described = f"the feasible walks of experiment {walk_experiment}"
    for b in ids:
        log.info(
            "base %d: %d drones, %d candidate sorties from %s",
            b,
            drones[b],
            len(pools[b].routes) if b in pools else 0,
            described,
        )
    return pools, facts


Flight = tuple[pd.DataFrame, list[np.ndarray], pd.DataFrame]


def fly_with_and_without(
    pools: Mapping[int, Pool],
    drones: Mapping[int, int],
    field: Field,
    origins: Mapping[int, tuple[int, int]],
    settings: CampaignRunSettings,
    busy: Mapping[tuple[int, int], Busy],
    before: np.ndarray | None,
    bases: Sequence[int],
) -> tuple[Flight, Flight]:
    """The campaign (:func:`fly_campaign`) flown around the deliveries ``busy`` ((base,
    drone) -> its delivery sorties, h) and without them (the same flight when ``busy`` is
    empty), a sortie in the air for its flight plan's length (each plan measured once for
    both) and one filming less than ``settings.min_new_share`` of its base's reach left."""
    scopes = campaign_scopes(field, origins, settings.budget_m)
    if settings.min_new_share:
        least = min_gains(field, scopes, bases, settings.min_new_share)
        log.info(
            "a sortie filming less than %g %% of its base's reach is not flown: %s",
            100 * settings.min_new_share,
            ", ".join(f"base {b} under {v:.2f}" for b, v in least.items()),
        )
    flown_m = flight_lengths(field, settings.missions)

    def fly(spans: Mapping[tuple[int, int], Busy] | None) -> Flight:
        return fly_campaign(
            pools,
            drones,
            field,
            origins,
            settings.schedule,
            settings.budget_m,
            flown_m,
            before,
            busy=spans,
            min_new_share=settings.min_new_share,
            scopes=scopes,
        )

    shared = fly(busy)
    return shared, (fly(None) if busy else shared)


def _write_campaign(
    outputs: CampaignOutputs,
    source: str,
    field: Field,
    settings: CampaignRunSettings,
    table: pd.DataFrame,
    routes: Sequence[np.ndarray],
    tables: tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame],
    no_fly: StrPath | None,
) -> None:
    """Write a campaign's ``outputs``: its schedule ``table``, the curves with and without
    the deliveries and the windows (``tables``), its sorties' ``routes``, GeoJSON, KML and
    QGroundControl plans (fenced off the zones of ``no_fly``). The plans are made first: one
    over missions.max_items stops the run before anything is written."""
    curve, alone, windows = tables
    speed_ms = settings.missions.speed_ms(settings.schedule.speed_kmh)
    zones = read_no_fly(no_fly) if no_fly else None
    builder = PlanBuilder(field, settings.missions, zones)
    plans, records, placemarks, plan_table = campaign_records(builder, table, routes, speed_ms)
    with atomic_path(outputs.schedule) as tmp:
        table.to_csv(tmp, index=False)
    for path, frame in (
        (outputs.curve, curve),
        (outputs.curve_no_deliveries, alone),
        (outputs.windows, windows),
    ):
        if path is not None:
            with atomic_path(path) as tmp:
                frame.to_csv(tmp, index=False)
    write_campaign_routes(table, routes, outputs.sorties)
    write_geojson(records, outputs.geojson)
    with atomic_path(outputs.kml) as tmp:
        tmp.write_text(kml_document(f"DroneGo {source} campaign", placemarks))
    out = Path(outputs.missions)
    out.mkdir(parents=True, exist_ok=True)
    for name, plan in plans.items():
        write_json(out / name, plan)
    with atomic_path(out / "plans.csv") as tmp:
        plan_table.to_csv(tmp, index=False)
    if len(plan_table):
        log.info(
            "plans at %.1f m/s: %d to %d mission items (median %g), lowest clearance %.1f m, "
            "%d no-fly zones fenced",
            speed_ms,
            plan_table["items"].min(),
            plan_table["items"].max(),
            plan_table["items"].median(),
            plan_table["min_clearance_m"].min(),
            len(builder.fences),
        )
    log.info("wrote %d QGroundControl plans to %s", len(plans), out)


def run_campaign(
    source: str,
    candidates: Sequence[StrPath],
    field_path: StrPath,
    bases_path: StrPath,
    fleet_path: StrPath,
    settings: CampaignRunSettings,
    outputs: CampaignOutputs,
    walk_experiment: str = "",
    filmed: Sequence[StrPath] = (),
    no_fly: StrPath | None = None,
    deliveries: StrPath | None = None,
) -> pd.DataFrame:
    """Schedule the campaign of ``source`` (``planner``: ``candidates`` are the pools of
    :func:`run_sorties`; ``walk``: the walk shards of ``walk_experiment``, whose feasible
    routes within the budget are the candidates) for every base of results/bases/bases.csv
    with its drones of results/fleet/fleet.csv, and write ``outputs`` (the plans fenced off
    the zones of the ``no_fly`` polygon file, when given). The cells under the routes of
    ``filmed`` (campaign.filmed) count as filmed before the campaign; a sortie is in the air
    for its flight plan's length at the schedule's speed, and one that would film less than
    ``settings.min_new_share`` of its base's reach is not flown.

    The delivery sorties of ``deliveries`` (results/delivery/schedule.csv; None: none) flown
    by the reconnaissance drone's type (column ``drone_type``) keep their drone, (base,
    drone), busy: the campaign flies in the time they leave (docs/model.md section 13); those
    of another type do not touch it. The campaign is flown a second time without them, and
    its curve written to ``outputs.curve_no_deliveries``. Returns the schedule table."""
    field = read_field(field_path)
    before = filmed_before(field, filmed) if filmed else None
    bases = pd.read_csv(bases_path)
    fleet_table = pd.read_csv(fleet_path)
    ids = [int(b) for b in bases["base"]]
    drones = {b: base_drones(fleet_table, b, settings.routes) for b in ids}
    pools, facts = _read_pools(source, candidates, ids, drones, settings.budget_m, walk_experiment)
    origins = {b: base_origin(bases, b) for b in ids}
    windows = windows_table(settings.schedule)
    log.info(
        "sorties fly at %.1f m/s (%s, the flight plans' speed; missions.max_speed_ms %g) in "
        "%d flying windows, %.1f h of the %g h from %s",
        settings.schedule.speed_kmh / 3.6,
        settings.drone,
        settings.missions.max_speed_ms,
        len(windows),
        float((windows["end_h"] - windows["start_h"]).sum()),
        settings.schedule.hours,
        settings.schedule.local(0.0) or "the start",
    )
    busy: dict[tuple[int, int], list[tuple[float, float]]] = {}
    if deliveries is not None:
        shared = shared_deliveries(deliveries, settings.drone)
        _log_shared(shared, drones, settings.drone)
        busy = busy_intervals(shared)
    flights = fly_with_and_without(pools, drones, field, origins, settings, busy, before, ids)
    schedule, routes, curve = flights[0]
    alone = flights[1][2].copy()
    curve.insert(0, "source", source)
    alone.insert(0, "source", source)
    if before is not None:
        log.info(
            "%d cells filmed before the campaign (campaign.filmed): %.1f %% of the road "
            "importance within reach; new coverage counts only the rest",
            int(before.sum()),
            100 * float(curve.loc[curve["scope"] == "all", "share"].iloc[0]),
        )
    table = schedule_table(schedule, curve, source, settings.drone, facts)
    for target in settings.targets:
        hours, without = hours_to(curve, "all", target), hours_to(alone, "all", target)
        log.info(
            "%d sorties; %g %% of the road importance within reach filmed after %s (%s "
            "without the deliveries, in %d sorties)",
            len(table),
            100 * target,
            _after(settings.schedule, hours),
            _after(settings.schedule, without),
            len(flights[1][0]),
        )
    _write_campaign(
        outputs, source, field, settings, table, routes, (curve, alone, windows), no_fly
    )
    return table
