"""Place the bases: weighted k-means over road points and destinations (docs/model.md section 5)."""

import logging

import pandas as pd

from dronego.data.destinations import locate_destinations, read_destinations
from dronego.data.field import read_field
from dronego.files import atomic_path
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.bases import (
    bases_layers,
    bases_table,
    choose_bases,
    layouts_table,
    tight_text,
    unreachable_text,
)
from dronego.logs import setup_logging
from dronego.plots.fleet import plot_bases


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("cluster_bases")
    inputs, params = snakemake.input, snakemake.params
    settings = BaseSettings(**params.settings)
    field = read_field(inputs.field)
    destinations = locate_destinations(
        read_destinations(inputs.destinations), field.grid, field.land, source=inputs.destinations
    )
    chosen, layouts, sample = choose_bases(
        field=field,
        destinations=destinations,
        plans=pd.read_csv(inputs.plans),
        settings=settings,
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
    for name, table in (("bases", bases), ("assignment", assignment), ("by_k", by_k)):
        with atomic_path(snakemake.output[name]) as tmp:
            table.round(4).to_csv(tmp, index=False)
    points, dest_points = bases_layers(bases, destinations, assignment)
    with atomic_path(snakemake.output.gpkg) as tmp:
        points.to_file(tmp, layer="bases", driver="GPKG")
        dest_points.to_file(tmp, layer="destinations", driver="GPKG")
    plot_bases(
        field,
        bases,
        destinations,
        assignment,
        sample,
        snakemake.output.figure,
        title=f"{params.name}: k = {chosen.k}",
        range_model=settings.range_model,
    )
    log.info("k=%d bases at %s", chosen.k, by_k.loc[by_k["chosen"], "bases"].iloc[0])


main(snakemake)
