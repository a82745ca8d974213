"""Compare the campaigns of every source (docs/model.md section 10): the summary table (with the
hours to each target without the deliveries that share the drones, section 13) and the
coverage curve of all of them on one plot, the nights (outside the flying windows) shaded."""

import logging

import pandas as pd

from dronego.campaign.daylight import Clock, parse_start, resolve_timezone
from dronego.campaign.summary import (
    campaign_summary,
    clock_column,
    no_deliveries_column,
    target_column,
)
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.plots.campaign import plot_coverage_curve


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("summarise_campaigns")
    params = snakemake.params
    schedules = pd.concat([pd.read_csv(p) for p in snakemake.input.schedules], ignore_index=True)
    curves = pd.concat([pd.read_csv(p) for p in snakemake.input.curves], ignore_index=True)
    alone = pd.concat(
        [pd.read_csv(p) for p in snakemake.input.curves_no_deliveries], ignore_index=True
    )
    clock = Clock(parse_start(params.start, resolve_timezone(params.timezone, params.bbox)))
    summary = campaign_summary(schedules, curves, params.targets, params.hours, clock, alone)
    for r in summary[summary["scope"] == "all"].to_dict("records"):
        hours = ", ".join(
            (
                f"{100 * t:g} % in {h:.2f} h ({r[clock_column(t)]})"
                if h == h
                else f"{100 * t:g} % not reached"
            )
            + (f" ({w:.2f} h without the deliveries)" if w == w else " (not without them)")
            for t in params.targets
            for h, w in [(r[target_column(t)], r[no_deliveries_column(t)])]
        )
        log.info(
            "%s: %.1f %% filmed before, %d sorties, %.1f %% filmed in %g h from %s; %s",
            r["source"],
            100 * r["share_filmed_before"],
            r["sorties"],
            100 * r["share"],
            params.hours,
            clock.iso(0.0),
            hours,
        )
    with atomic_path(snakemake.output.summary) as tmp:
        summary.to_csv(tmp, index=False)
    plot_coverage_curve(
        curves,
        snakemake.output.figure,
        params.targets,
        hours=params.hours,
        title=f"{params.name}: campaign",
        windows=pd.read_csv(snakemake.input.windows[0]),
        clock=clock,
    )


main(snakemake)
