"""Build the field GeoTIFF, its quick-look map and summary from the retrieved inputs."""

from dronego.data.field import FieldSettings
from dronego.data.run import FieldInputs, FieldOutputs, run_field
from dronego.logs import setup_logging
from dronego.plots.field import plot_field

#: The inputs of rule build_field that name a retrieved dataset, the destinations or the
#: no-fly zones.
INPUTS = ("elevation", "roads", "destinations", "land", "contours", "no_fly")


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    run = run_field(
        FieldInputs(**{name: inputs[name] for name in INPUTS if name in inputs.keys()}),
        FieldSettings.from_config(params.field, params.bbox),
        FieldOutputs(field=output.field, summary=output.summary),
    )
    plot_field(run.field, run.destinations, output.quicklook, title=f"DroneGo field: {params.name}")


main(snakemake)
