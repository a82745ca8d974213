"""Drones per base and feasible base-to-base medicine transfers (docs/model.md section 5)."""

import json
import logging
from pathlib import Path

import pandas as pd

from dronego.files import atomic_path
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.base_tables import base_distances
from dronego.fleet.run import paper_fleet
from dronego.fleet.selection import fleet_warnings, medicine_transfers
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.plots.fleet import delivery_packing_panels, plot_bay_packings
from dronego.tradeoff.mixes import recommended_fleet


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("select_fleet")
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    bases = pd.read_csv(inputs.bases)
    assignment = pd.read_csv(inputs.assignment)
    settings = BaseSettings(**params.reach)
    table = paper_fleet(
        bases,
        assignment,
        pd.read_csv(inputs.splits),
        fleet,
        settings,
        params.spares_factor,
        params.tethered_per_base,
    )
    if params.fill == "recommended":
        table = recommended_fleet(table, inputs.recommendation[0], fleet, params.spares_factor)
    transfers = medicine_transfers(bases, table, fleet, params.mdc_factor, base_distances(bases))
    for base, group in table.groupby("base"):
        log.info(
            "base %s: %s",
            base,
            ", ".join(f"{r.drone} x {r.count} ({r.role})" for r in group.itertuples()),
        )
    for message in fleet_warnings(table, settings.range_model):
        log.warning(message)
    log.info(
        "%d feasible base-to-base transfers of %d checked",
        int(transfers["feasible"].sum()),
        len(transfers),
    )
    with atomic_path(snakemake.output.fleet) as tmp:
        table.round(4).to_csv(tmp, index=False)
    with atomic_path(snakemake.output.transfers) as tmp:
        transfers.round(4).to_csv(tmp, index=False)
    # The cargo-bay packing each base's delivery drone flies to each of its destinations.
    placements = json.loads(Path(inputs.placements).read_text())
    plot_bay_packings(
        delivery_packing_panels(table, assignment, placements), snakemake.output.figure
    )


main(snakemake)
