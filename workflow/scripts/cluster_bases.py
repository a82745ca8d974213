"""Place the bases: weighted k-means over road points and destinations (docs/model.md section 5)."""

from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.run import BasesOutputs, run_bases
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.plots.fleet import plot_bases


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    settings = BaseSettings(**params.settings)
    run = run_bases(
        inputs.field,
        inputs.destinations,
        inputs.plans,
        settings,
        BasesOutputs(
            bases=output.bases, assignment=output.assignment, by_k=output.by_k, gpkg=output.gpkg
        ),
        splits_path=inputs.splits,
        fleet=read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container),
    )
    plot_bases(
        run.field,
        run.bases,
        run.destinations,
        run.chosen.assignment,
        run.sample,
        output.figure,
        title=f"{params.name}: k = {run.chosen.k}",
        range_model=settings.range_model,
    )


main(snakemake)
