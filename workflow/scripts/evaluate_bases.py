"""Place k bases and fly them with the paper's fill (docs/model.md section 14): which
destinations they reach as flown, their deliveries and their campaign's hours
(:func:`dronego.tradeoff.run.run_bases_k`)."""

from dronego.campaign.inputs import SortieSettings
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.tradeoff.run import SystemInputs, run_bases_k, system_settings


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    delivery, campaign = system_settings(params, fleet)
    sorties = SortieSettings.from_config(
        params.sortie_campaign,
        params.planner,
        params.mfd_km,
        fleet,
        params.seed,
        missions=params.missions,
        bbox=params.bbox,
    )
    run_bases_k(
        int(snakemake.wildcards.k),
        inputs.chosen,
        inputs.plans,
        SystemInputs(inputs.field, inputs.destinations, inputs.splits, list(inputs.filmed)),
        fleet,
        BaseSettings(**params.reach),
        sorties,
        delivery,
        campaign,
        params.tethered_per_base,
        snakemake.output.row,
        pool_paths=list(inputs.pools),
    )


main(snakemake)
