"""Plan the trade-off sweep's candidate sorties of one base (docs/model.md section 14): a
section 10 pool for the base's largest container mix, which every mix of the base flies, its
first sorties started from the main campaign's pool when there is one to share
(:func:`dronego.campaign.run.run_sorties`)."""

import pandas as pd

from dronego.campaign.inputs import SortieSettings
from dronego.campaign.run import run_sorties
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.tradeoff.run import sweep_drones


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    base = int(snakemake.wildcards.base)
    run_sorties(
        base,
        inputs.field,
        inputs.bases,
        None,
        SortieSettings.from_config(
            params.campaign,
            params.planner,
            params.mfd_km,
            fleet,
            params.seed,
            missions=params.missions,
            bbox=params.bbox,
        ),
        snakemake.output.pool,
        filmed=list(inputs.filmed),
        distances_path=inputs.distances,
        drones=sweep_drones(pd.read_csv(inputs.mixes), base),
        given_path=inputs.given[0] if inputs.given else None,
    )


main(snakemake)
