"""Plan the medical deliveries (docs/model.md section 13): paths as flown, loads split to
reach, the daily schedule on the drones' timeline, surge capacity and stock, flight plans
(:func:`dronego.delivery.run.run_deliveries`)."""

from dronego.delivery.run import DeliveryOutputs, run_deliveries
from dronego.delivery.settings import DeliverySettings
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params, output = snakemake.input, snakemake.params, snakemake.output
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    settings = DeliverySettings.from_config(
        reach=params.reach,
        delivery=params.delivery,
        campaign=params.campaign,
        missions=params.missions,
        spares_factor=params.spares_factor,
        bbox=params.bbox,
        fleet=fleet,
    )
    run_deliveries(
        inputs.field,
        inputs.bases,
        inputs.assignment,
        inputs.fleet,
        inputs.splits,
        inputs.containers,
        inputs.destinations,
        fleet,
        settings,
        DeliveryOutputs(
            output.schedule, output.summary, output.geojson, output.kml, output.missions
        ),
        no_fly=inputs.no_fly[0] if inputs.no_fly else None,
    )


main(snakemake)
