"""Plan the candidate campaign sorties of one base (docs/model.md section 10): as many as its
reconnaissance drones can fly within the flying windows of campaign.hours, planned jointly or
one after another on the roads not filmed yet (campaign.filmed)
(:func:`dronego.campaign.run.run_sorties`)."""

from dronego.campaign.inputs import SortieSettings
from dronego.campaign.run import run_sorties
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    settings = SortieSettings.from_config(
        params.campaign,
        params.planner,
        params.mfd_km,
        fleet,
        params.seed,
        missions=params.missions,
        bbox=params.bbox,
    )
    run_sorties(
        int(snakemake.wildcards.base),
        inputs.field,
        inputs.bases,
        inputs.fleet,
        settings,
        snakemake.output.pool,
        filmed=list(inputs.filmed),
        distances_path=inputs.distances,
    )


main(snakemake)
