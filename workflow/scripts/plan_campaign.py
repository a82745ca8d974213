"""Schedule the reconnaissance campaign of one source (docs/model.md section 10): every
reconnaissance drone of every base flies sorties back to back, in the time its medical
deliveries leave (section 13); the schedule, the coverage curve (and the one without the
deliveries), the flying windows, the sorties as routes, GeoJSON, KML and one QGroundControl
plan per sortie (:func:`dronego.campaign.run.run_campaign`)."""

from dronego.campaign.inputs import CampaignRunSettings
from dronego.campaign.run import CampaignOutputs, run_campaign
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params, output = snakemake.input, snakemake.params, snakemake.output
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    settings = CampaignRunSettings.from_config(
        params.campaign,
        params.planner,
        params.mfd_km,
        fleet,
        params.missions,
        bbox=params.bbox,
    )
    outputs = CampaignOutputs(
        output.schedule,
        output.curve,
        output.sorties,
        output.geojson,
        output.kml,
        output.missions,
        output.windows,
        curve_no_deliveries=output.curve_no_deliveries,
    )
    run_campaign(
        snakemake.wildcards.source,
        inputs.candidates,
        inputs.field,
        inputs.bases,
        inputs.fleet,
        settings,
        outputs,
        params.walk_experiment,
        filmed=list(inputs.filmed),
        no_fly=inputs.get("no_fly") or None,
        deliveries=inputs.deliveries,
    )


main(snakemake)
