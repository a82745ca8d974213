"""Schedule the reconnaissance campaign of one source (docs/model.md section 10): every
reconnaissance drone of every base flies sorties back to back; the schedule, the coverage
curve, the sorties as routes, GeoJSON, KML and one QGroundControl plan per sortie."""

import logging
from pathlib import Path

import pandas as pd

from dronego.campaign.exports import campaign_records, schedule_table, write_campaign_routes
from dronego.campaign.inputs import base_drones, schedule_settings, sortie_budget_m
from dronego.campaign.pools import read_pool, walk_pool
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.schedule import coverage_curve, hours_to, pool_shares, schedule_campaign
from dronego.data.field import read_field
from dronego.export.missions import kml_document
from dronego.files import atomic_path, write_geojson, write_json
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.walk.batch import base_origin, read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("plan_campaign")
    inputs, params = snakemake.input, snakemake.params
    source = snakemake.wildcards.source
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    budget_m = sortie_budget_m(fleet, params.mfd_km, params.planner["reserve_share"])
    settings = schedule_settings(fleet, params.campaign)
    field = read_field(inputs.field)
    bases = pd.read_csv(inputs.bases)
    fleet_table = pd.read_csv(inputs.fleet)
    ids = [int(b) for b in bases["base"]]
    drones = {b: base_drones(fleet_table, b, params.planner["routes"]) for b in ids}
    if source == "planner":
        tables = [pd.read_parquet(p) for p in inputs.candidates]
        facts = pd.concat([t.drop(columns="route") for t in tables], ignore_index=True)
        pools = {int(t["base"].iloc[0]): read_pool(t) for t in tables if len(t)}
        described = f"the planner's pools ({facts['method'].iloc[0]})"
    else:
        walks = read_walks(inputs.candidates, routes=True)
        pools = {b: walk_pool(walks[walks["base"] == b], budget_m) for b in ids}
        facts = None
        described = f"the feasible walks of experiment {params.walk_experiment}"
    for b in ids:
        log.info(
            "base %d: %d drones, %d candidate sorties from %s",
            b,
            drones[b],
            len(pools[b].routes) if b in pools else 0,
            described,
        )
    importance = field.importance.ravel().astype(float)
    width = field.grid.width
    schedule, routes = schedule_campaign(pools, drones, importance, width, settings)
    origins = {b: base_origin(bases, b) for b in ids}
    scopes = campaign_scopes(field, origins, budget_m)
    curve = coverage_curve(schedule, routes, importance, width, scopes)
    curve.insert(0, "source", source)
    curve["pool_share"] = curve["scope"].map(pool_shares(pools, importance, width, scopes))
    drone = reconnaissance_drone(fleet)
    table = schedule_table(schedule, curve, source, drone, facts)
    for target in params.campaign["targets"]:
        hours = hours_to(curve, "all", target)
        log.info(
            "%d sorties; %g %% of the road importance within reach filmed after %s",
            len(table),
            100 * target,
            f"{hours:.2f} h" if hours == hours else f"more than {settings.hours:g} h",
        )
    with atomic_path(snakemake.output.schedule) as tmp:
        table.to_csv(tmp, index=False)
    with atomic_path(snakemake.output.curve) as tmp:
        curve.to_csv(tmp, index=False)
    write_campaign_routes(table, routes, snakemake.output.sorties)
    speed_ms = settings.speed_kmh / 3.6
    plans, records, placemarks = campaign_records(field, table, routes, params.height_m, speed_ms)
    write_geojson(records, snakemake.output.geojson)
    with atomic_path(snakemake.output.kml) as tmp:
        tmp.write_text(kml_document(f"DroneGo {source} campaign", placemarks))
    out = Path(snakemake.output.missions)
    out.mkdir(parents=True, exist_ok=True)
    for name, plan in plans.items():
        write_json(out / name, plan)
    log.info("wrote %d QGroundControl plans to %s", len(plans), out)


main(snakemake)
