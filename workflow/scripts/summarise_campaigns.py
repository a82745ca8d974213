"""Compare the campaigns of every source (docs/model.md section 10): the summary table and the
coverage curve of all of them on one plot."""

import logging

import pandas as pd

from dronego.campaign.summary import campaign_summary, target_column
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.plots.campaign import plot_coverage_curve


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("summarise_campaigns")
    params = snakemake.params
    schedules = pd.concat([pd.read_csv(p) for p in snakemake.input.schedules], ignore_index=True)
    curves = pd.concat([pd.read_csv(p) for p in snakemake.input.curves], ignore_index=True)
    summary = campaign_summary(schedules, curves, params.targets, params.hours)
    for r in summary[summary["scope"] == "all"].itertuples():
        hours = ", ".join(
            f"{100 * t:g} % in {h:.2f} h" if h == h else f"{100 * t:g} % not reached"
            for t in params.targets
            for h in [getattr(r, target_column(t))]
        )
        log.info(
            "%s: %d sorties, %.1f %% filmed in %g h; %s",
            r.source,
            r.sorties,
            100 * r.share,
            params.hours,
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
    )


main(snakemake)
