"""Plan the candidate campaign sorties of one base (docs/model.md section 10): as many as its
reconnaissance drones can fly within campaign.hours, planned jointly or one after another."""

import logging
from dataclasses import asdict

import pandas as pd

from dronego.campaign.inputs import base_drones, pool_settings, schedule_settings, sortie_budget_m
from dronego.campaign.pools import planner_pool, pool_table
from dronego.data.field import read_field
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.planner.plan import prepare
from dronego.planner.tables import write_plans
from dronego.walk.batch import base_origin


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("plan_sorties")
    inputs, params = snakemake.input, snakemake.params
    base = int(snakemake.wildcards.base)
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    budget_m = sortie_budget_m(fleet, params.mfd_km, params.planner["reserve_share"])
    settings = schedule_settings(fleet, params.campaign)
    planner = pool_settings(budget_m, params.planner, params.campaign, params.seed)
    drones = base_drones(pd.read_csv(inputs.fleet), base, params.planner["routes"])
    sorties = drones * settings.sorties_per_drone(planner.budget_m)
    field = read_field(inputs.field)
    prepared = prepare(field, base_origin(pd.read_csv(inputs.bases), base), planner)
    log.info(
        "base %d: %d drones, %d sorties of at most %.0f m in %g h; %d road cells within "
        "reach; distances in %.1f s; planning them (%s, %g s)",
        base,
        drones,
        sorties,
        planner.budget_m,
        settings.hours,
        prepared.clients,
        prepared.prepare_s,
        params.campaign["method"],
        planner.time_limit_s,
    )
    pool, facts = planner_pool(
        prepared, sorties, planner, field.grid.width * field.grid.height, params.campaign["method"]
    )
    log.info("%s", ", ".join(f"{k} {v}" for k, v in asdict(facts).items()))
    table = pool_table(base, pool, facts, prepared, planner)
    log.info(
        "pool of %d routes covering %.1f of the %.1f road importance within reach",
        len(pool.routes),
        facts.set_coverage,
        float(prepared.graph.importance[prepared.nodes].sum()),
    )
    write_plans(table, pool.routes, snakemake.output.pool)


main(snakemake)
