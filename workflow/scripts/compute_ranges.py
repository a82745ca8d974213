"""D(l), MFD and reach radii for every (destination, drone) pair (docs/model.md section 3)."""

import logging

from dronego.data.destinations import read_destinations
from dronego.files import atomic_path
from dronego.fleet.loads import range_speeds_kmh
from dronego.fleet.ranges import compute_ranges
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs = snakemake.input
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    params = snakemake.params
    cap = params.max_speed_ms if params.range_speed == "flown" else None
    ranges = compute_ranges(
        read_destinations(inputs.destinations),
        fleet,
        params.mdc_factor,
        range_speeds_kmh(fleet, cap),
    )
    logging.getLogger("compute_ranges").info(
        "%d (destination, drone) pairs, %d within payload; speed per drone (km/h): %s; "
        "MFD per drone (km, catalogue speed): %s",
        len(ranges),
        int(ranges["within_payload"].sum()),
        ranges.groupby("drone")["speed_kmh"].first().round(1).to_dict(),
        ranges.groupby("drone")["MFD_km"].first().round(2).to_dict(),
    )
    with atomic_path(snakemake.output.ranges) as tmp:
        ranges.round(4).to_csv(tmp, index=False)


main(snakemake)
