"""Draw the timeline of every base's drones (docs/model.md section 13): its delivery and
reconnaissance sorties, the nights shaded (:func:`dronego.plots.delivery.plot_timelines`)."""

import logging

import pandas as pd

from dronego.campaign.daylight import Clock, parse_start, resolve_timezone
from dronego.logs import setup_logging
from dronego.plots.delivery import plot_timelines


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    i, params = snakemake.input, snakemake.params
    clock = Clock(parse_start(params.start, resolve_timezone(params.timezone, params.bbox)))
    written = plot_timelines(
        pd.read_csv(i.deliveries),
        pd.read_csv(i.reconnaissance),
        pd.read_csv(i.windows),
        pd.read_csv(i.bases),
        snakemake.output[0],
        clock,
        hours=params.hours,
    )
    logging.getLogger("plot_timelines").info(
        "%d timelines written to %s", len(written), snakemake.output[0]
    )


main(snakemake)
