"""Plan the reconnaissance routes of one base (docs/model.md section 9): its single-route and
fleet problems, with bounds and the solver's progress (:func:`dronego.planner.run.run_planner`)."""

from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.planner.plan import PlannerSettings
from dronego.planner.run import run_planner


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    run_planner(
        int(snakemake.wildcards.base),
        inputs.field,
        inputs.bases,
        inputs.fleet,
        PlannerSettings.from_config(params.planner, params.mfd_km, fleet, params.seed),
        snakemake.output.plans,
        snakemake.output.progress,
        distances_path=inputs.distances,
    )


main(snakemake)
