"""The campaign's entry points (docs/model.md section 10), with explicit paths: a base's
candidate sorties (:func:`run_sorties`, rule plan_sorties) and a source's campaign
(:func:`run_campaign`, rule plan_campaign). :func:`fly_campaign` is the campaign of given
pools, in memory."""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from dronego.campaign.exports import campaign_records, schedule_table, write_campaign_routes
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
from dronego.export.missions import PlanBuilder, kml_document
from dronego.files import StrPath, atomic_path, write_geojson, write_json
from dronego.fleet.reconnaissance import base_drones, base_origin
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
) -> tuple[pd.DataFrame, Pool, PoolFacts]:
    """Plan the candidate sorties of ``base``: as many as its reconnaissance drones can fly
    within the horizon, by ``settings.method``; write them to ``pool_path`` (Parquet, the
    walk shards' format). Inputs: the field GeoTIFF, results/bases/bases.csv and
    results/fleet/fleet.csv. Returns the pool's table, the pool and how it was made."""
    schedule, planner = settings.schedule, settings.planner
    drones = base_drones(pd.read_csv(fleet_path), base, planner.routes)
    sorties = drones * schedule.sorties_per_drone(planner.budget_m)
    field = read_field(field_path)
    prepared = prepare(field, base_origin(pd.read_csv(bases_path), base), planner)
    log.info(
        "base %d: %d drones, %d sorties of at most %.0f m in %g h; %d road cells within "
        "reach; distances in %.1f s; planning them (%s, %g s)",
        base,
        drones,
        sorties,
        planner.budget_m,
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
) -> tuple[pd.DataFrame, list[np.ndarray], pd.DataFrame]:
    """The campaign of ``drones`` per base flying their base's pool: the schedule, its
    sorties' routes, and the coverage curve of every scope of
    :func:`~dronego.campaign.reach.campaign_scopes` (reach judged with sorties of at most
    ``budget_m`` metres), with the share all the pools' candidates film (``pool_share``)."""
    importance = field.importance.ravel().astype(float)
    width = field.grid.width
    schedule, routes = schedule_campaign(pools, drones, importance, width, settings)
    scopes = campaign_scopes(field, origins, budget_m)
    curve = coverage_curve(schedule, routes, importance, width, scopes)
    curve["pool_share"] = curve["scope"].map(pool_shares(pools, importance, width, scopes))
    return schedule, routes, curve


@dataclass(frozen=True)
class CampaignOutputs:
    """Where a campaign is written: the schedule and curve (CSV), the sorties with routes
    (Parquet), GeoJSON and KML, and a folder of QGroundControl plans."""

    schedule: StrPath
    curve: StrPath
    sorties: StrPath
    geojson: StrPath
    kml: StrPath
    missions: StrPath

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
    no_fly: StrPath | None = None,
) -> pd.DataFrame:
    """Schedule the campaign of ``source`` (``planner``: ``candidates`` are the pools of
    :func:`run_sorties`; ``walk``: the walk shards of ``walk_experiment``, whose feasible
    routes within the budget are the candidates) for every base of results/bases/bases.csv
    with its drones of results/fleet/fleet.csv, and write ``outputs`` (the plans fenced off
    the zones of the ``no_fly`` polygon file, when given). Returns the schedule table."""
    field = read_field(field_path)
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
    schedule, routes, curve = fly_campaign(
        pools, drones, field, origins, settings.schedule, settings.budget_m
    )
    curve.insert(0, "source", source)
    table = schedule_table(schedule, curve, source, settings.drone, facts)
    for target in settings.targets:
        hours = hours_to(curve, "all", target)
        log.info(
            "%d sorties; %g %% of the road importance within reach filmed after %s",
            len(table),
            100 * target,
            f"{hours:.2f} h" if hours == hours else f"more than {settings.schedule.hours:g} h",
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
