"""Retrieve elevation tiles: verified copies from the mirror, USGS 3DEP / Copernicus GLO-30
downloads, or the user's own GeoTIFFs (data.files.elevation)."""

from pathlib import Path

from dronego.data.files import copy_elevation_files
from dronego.data.retrieve import copy_role_to_folder, download_elevation
from dronego.files import write_json
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    params = snakemake.params
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    if params.source == "mirror":
        record = copy_role_to_folder(params.mirror, "elevation_tile", out)
    elif params.source == "files":
        record = copy_elevation_files(
            params.dem_files, params.bbox, out, contours=params.contours_given
        )
    else:
        record = download_elevation(params.bbox, params.elevation, params.urls, out, **params.http)
    write_json(out / "provenance.json", record)


main(snakemake)
