"""Write a base's flight briefing (issue 23): results/briefings/base_{n}.pdf and the zip
beside it (:func:`dronego.briefing.run.run_briefing`)."""

from dronego.briefing.run import BriefingInputs, run_briefing
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    i = snakemake.input
    inputs = BriefingInputs(
        field=i.field,
        bases=i.bases,
        assignment=i.assignment,
        destinations=i.destinations,
        fleet=i.fleet,
        containers=i.containers,
        schedule=i.schedule,
        windows=i.windows,
        sorties=i.sorties,
        kml=i.kml,
        missions=i.missions,
    )
    run_briefing(
        int(snakemake.wildcards.base),
        inputs,
        snakemake.output.pdf,
        snakemake.output.bundle,
        source=snakemake.params.source,
    )


main(snakemake)
