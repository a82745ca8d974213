"""Write a base's flight briefing (issues 23, 28): results/briefings/base_{n}.pdf, with its
delivery timetable page, and the zip beside it with its reconnaissance and delivery plans
(:func:`dronego.briefing.run.run_briefing`)."""

from dronego.briefing.run import BriefingInputs, briefing_budget_m, run_briefing
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    i, params = snakemake.input, snakemake.params
    fleet = read_fleet(i.drones, i.bays, i.packages, i.container)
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
        delivery_schedule=i.delivery_schedule,
        delivery_summary=i.delivery_summary,
        delivery_missions=i.delivery_missions,
    )
    run_briefing(
        int(snakemake.wildcards.base),
        inputs,
        snakemake.output.pdf,
        snakemake.output.bundle,
        source=params.source,
        budget_m=briefing_budget_m(fleet, params.mfd_km, params.reserve_share, params.max_speed_ms),
    )


main(snakemake)
