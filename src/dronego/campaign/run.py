"""The campaign's entry points (docs/model.md section 10), with explicit paths: a base's
candidate sorties (:func:`run_sorties`, rule plan_sorties) and a source's campaign
(:func:`run_campaign`, rule plan_campaign). :func:`fly_campaign` is the campaign of given
pools, in memory."""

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
    CampaignSettings,
    coverage_curve,
    hours_to,
    pool_shares,
    schedule_campaign,
)
from dronego.data.field import Field, read_field
from dronego.data.no_fly import read_no_fly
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
) -> tuple[pd.DataFrame, Pool, PoolFacts]:
    """Plan the candidate sorties of ``base``: as many as its reconnaissance drones can fly
    within the flying windows of the horizon, by ``settings.method``, on the road importance
    not filmed yet (the cells under the routes of ``filmed``, campaign.filmed, count as
    filmed); write them to ``pool_path`` (Parquet, the walk shards' format). Inputs: the
    field GeoTIFF, results/bases/bases.csv, results/fleet/fleet.csv and the base's distances
    (results/plans/distances/{base}.npz of rule compute_distances, at the route budget: the
    sorties' clients are a subset; None: computed here). Returns the pool's table, the pool
    and how it was made."""
    schedule, planner = settings.schedule, settings.planner
    drones = base_drones(pd.read_csv(fleet_path), base, planner.routes)
    sorties = drones * schedule.sorties_per_drone(planner.budget_m)
    field = read_field(field_path)
    if filmed:
        before = filmed_before(field, filmed).reshape(field.grid.shape)
        log.info(
            "base %d: %d cells (%.1f road importance) filmed before, left out of the pool",
            base,
            int(before.sum()),
            float(field.importance[before].sum()),
        )
        field = replace(field, importance=np.where(before, 0, field.importance))
    origin = base_origin(pd.read_csv(bases_path), base)
    distances = None
    if distances_path is not None:
        distances = read_distances(distances_path)
        distances.check(base, origin, planner.budget_m, planner.exact_radius_m)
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
        prepared, sorties, planner, field.grid.width * field.grid.height, settings.method
    )
    log.info("%s", ", ".join(f"{k} {v}" for k, v in asdict(facts).items()))
    table = pool_table(base, pool, facts, prepared, planner)
    log.info(
        "pool of %d routes covering %.1f of the %.1f road importance within reach",
        len(pool.routes),
        facts.set_coverage,
        float(prepared.graph.importance[prepared.nodes].sum()),
    )
    write_plans(table, pool.routes, pool_path)
    return table, pool, facts


def fly_campaign(
    pools: Mapping[int, Pool],
    drones: Mapping[int, int],
    field: Field,
    origins: Mapping[int, tuple[int, int]],
    settings: CampaignSettings,
    budget_m: float,
    flown_m: Callable[[np.ndarray], float] | None = None,
    before: np.ndarray | None = None,
) -> tuple[pd.DataFrame, list[np.ndarray], pd.DataFrame]:
    """The campaign of ``drones`` per base flying their base's pool: the schedule, its
    sorties' routes, and the coverage curve of every scope of
    :func:`~dronego.campaign.reach.campaign_scopes` (reach judged with sorties of at most
    ``budget_m`` metres), with the share all the pools' candidates film (``pool_share``).
    ``flown_m``: a route's flight-plan length (m; None: the pool's); ``before``: the cells
    (bool, flat) filmed before the campaign."""
    importance = field.importance.ravel().astype(float)
    width = field.grid.width
    schedule, routes = schedule_campaign(
        pools, drones, importance, width, settings, flown_m, before
    )
    scopes = campaign_scopes(field, origins, budget_m)
    curve = coverage_curve(schedule, routes, importance, width, scopes, before)
    curve["pool_share"] = curve["scope"].map(pool_shares(pools, importance, width, scopes, before))
    return schedule, routes, curve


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


@dataclass(frozen=True)
class CampaignOutputs:
    """Where a campaign is written: the schedule and curve (CSV), the sorties with routes
    (Parquet), GeoJSON and KML, a folder of QGroundControl plans and the flying windows
    (CSV; None: not written)."""

    schedule: StrPath
    curve: StrPath
    sorties: StrPath
    geojson: StrPath
    kml: StrPath
    missions: StrPath
    windows: StrPath | None = None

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
        )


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
) -> pd.DataFrame:
    """Schedule the campaign of ``source`` (``planner``: ``candidates`` are the pools of
    :func:`run_sorties`; ``walk``: the walk shards of ``walk_experiment``, whose feasible
    routes within the budget are the candidates) for every base of results/bases/bases.csv
    with its drones of results/fleet/fleet.csv, and write ``outputs`` (the plans fenced off
    the zones of the ``no_fly`` polygon file, when given). The cells under the routes of
    ``filmed`` (campaign.filmed) count as filmed before the campaign; a sortie is in the air
    for its flight plan's length at the schedule's speed. Returns the schedule table."""
    field = read_field(field_path)
    before = filmed_before(field, filmed) if filmed else None
    bases = pd.read_csv(bases_path)
    fleet_table = pd.read_csv(fleet_path)
    ids = [int(b) for b in bases["base"]]
    drones = {b: base_drones(fleet_table, b, settings.routes) for b in ids}
    if source == "planner":
        tables = [pd.read_parquet(p) for p in candidates]
        facts = pd.concat([t.drop(columns="route") for t in tables], ignore_index=True)
        pools = {int(t["base"].iloc[0]): read_pool(t) for t in tables if len(t)}
        described = f"the planner's pools ({facts['method'].iloc[0]})"
    else:
        walks = read_walks(candidates, routes=True)
        pools = {b: walk_pool(walks[walks["base"] == b], settings.budget_m) for b in ids}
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
    origins = {b: base_origin(bases, b) for b in ids}
    plan = settings.missions
    windows = windows_table(settings.schedule)
    log.info(
        "sorties fly at %.1f m/s (%s, the flight plans' speed; missions.max_speed_ms %g) in "
        "%d flying windows, %.1f h of the %g h from %s",
        settings.schedule.speed_kmh / 3.6,
        settings.drone,
        plan.max_speed_ms,
        len(windows),
        float((windows["end_h"] - windows["start_h"]).sum()),
        settings.schedule.hours,
        settings.schedule.local(0.0) or "the start",
    )
    schedule, routes, curve = fly_campaign(
        pools,
        drones,
        field,
        origins,
        settings.schedule,
        settings.budget_m,
        lambda route: flight_track(field, route, plan).length_m,
        before,
    )
    curve.insert(0, "source", source)
    if before is not None:
        log.info(
            "%d cells filmed before the campaign (campaign.filmed): %.1f %% of the road "
            "importance within reach; new coverage counts only the rest",
            int(before.sum()),
            100 * float(curve.loc[curve["scope"] == "all", "share"].iloc[0]),
        )
    table = schedule_table(schedule, curve, source, settings.drone, facts)
    for target in settings.targets:
        hours = hours_to(curve, "all", target)
        log.info(
            "%d sorties; %g %% of the road importance within reach filmed after %s",
            len(table),
            100 * target,
            f"{hours:.2f} h ({settings.schedule.local(hours)})"
            if hours == hours
            else f"more than {settings.schedule.hours:g} h",
        )
    # The plans first: one over missions.max_items stops the run before anything is written.
    speed_ms = settings.missions.speed_ms(settings.schedule.speed_kmh)
    zones = read_no_fly(no_fly) if no_fly else None
    builder = PlanBuilder(field, settings.missions, zones)
    plans, records, placemarks, plan_table = campaign_records(builder, table, routes, speed_ms)
    with atomic_path(outputs.schedule) as tmp:
        table.to_csv(tmp, index=False)
    with atomic_path(outputs.curve) as tmp:
        curve.to_csv(tmp, index=False)
    if outputs.windows is not None:
        with atomic_path(outputs.windows) as tmp:
            windows.to_csv(tmp, index=False)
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
    return table
