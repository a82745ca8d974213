"""Retrieve main roads: a verified copy from the mirror, OpenStreetMap through osmnx, or the
user's own roads file (data.files.roads)."""

from pathlib import Path

from dronego.data.files import copy_roads_file
from dronego.data.osm import configure_osmnx, download_roads
from dronego.data.retrieve import copy_role_to_folder
from dronego.files import write_json
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    params = snakemake.params
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    if params.source == "mirror":
        record = copy_role_to_folder(params.mirror, "roads", out)
    elif params.source == "files":
        record = copy_roads_file(
            params.roads_file,
            params.highway_classes,
            out / "roads.gpkg",
            attribute=params.roads_attribute,
            bbox=params.bbox,
        )
    else:
        configure_osmnx(
            params.overpass_url, params.overpass_timeout_s, params.use_cache, params.cache_folder
        )
        record = download_roads(params.bbox, params.highway_classes, out / "roads.gpkg")
    write_json(out / "provenance.json", record)


main(snakemake)
