"""Drones per base and feasible base-to-base medicine transfers (MODEL.md section 5)."""

import json
import logging

import pandas as pd

from dronego.bases import base_distances
from dronego.files import atomic_path
from dronego.fleet import fleet_warnings, medicine_transfers, read_fleet, select_fleet
from dronego.logs import setup_logging
from dronego.plots_fleet import plot_bay_packings

setup_logging(snakemake.log[0])
inputs, params = snakemake.input, snakemake.params
fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
bases = pd.read_csv(inputs.bases)
table = select_fleet(
    pd.read_csv(inputs.assignment),
    bases,
    pd.read_csv(inputs.plans),
    fleet,
    params.range_model,
    params.spares_factor,
    params.tethered_per_base,
    params.tight_margin_km,
)
transfers = medicine_transfers(bases, table, fleet, params.mdc_factor, base_distances(bases))
log = logging.getLogger("select_fleet")
for base, group in table.groupby("base"):
    log.info(
        "base %s: %s",
        base,
        ", ".join(f"{r.drone} x {r.count} ({r.role})" for r in group.itertuples()),
    )
for message in fleet_warnings(table, params.range_model):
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
placements = json.loads(open(inputs.placements).read())
assignment = pd.read_csv(inputs.assignment)
panels = []
for _, row in table[table["role"].str.contains("delivery")].iterrows():
    for dest in assignment.loc[assignment["base"] == row["base"], "destination"]:
        if row["drone"] in placements.get(dest, {}):
            panels.append(
                (f"base {row['base']}, {dest}", row["drone"], placements[dest][row["drone"]])
            )
plot_bay_packings(panels, snakemake.output.figure)
