"""Write the memo to HELP, Inc.'s CEO (Part 2 of the problem; docs/model.md section 14):
results/memo/memo.md and memo.pdf, at most two pages, from the run's results alone
(:func:`dronego.memo.run.run_memo`)."""

from dronego.logs import setup_logging
from dronego.memo.run import MemoInputs, MemoParams, run_memo


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    i, params = snakemake.input, snakemake.params
    inputs = MemoInputs(
        container_mix=i.container_mix,
        recommendation=i.recommendation,
        bases_k=i.bases_k,
        bases=i.bases,
        assignment=i.assignment,
        containers=i.containers,
        fleet=i.fleet,
        delivery_summary=i.delivery_summary,
        delivery_schedule=i.delivery_schedule,
        campaign_summary=i.campaign_summary,
        no_fly=[i.no_fly] if isinstance(i.no_fly, str) else list(i.no_fly),
    )
    settings = MemoParams(
        name=str(params.name),
        fill=str(params.fill),
        targets=tuple(float(t) for t in params.targets),
        hours=float(params.hours),
        start=params.start,
        timezone=str(params.timezone),
        tight_margin_km=float(params.tight_margin_km),
        min_supporting_days=float(params.min_supporting_days),
        source=str(params.source),
    )
    run_memo(inputs, settings, snakemake.output.md, snakemake.output.pdf)


main(snakemake)
