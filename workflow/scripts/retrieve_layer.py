"""Retrieve an optional vector layer (land outline or contours): from the mirror, the path or
URL given in the config, or the user's own file (data.files.<layer>)."""

from pathlib import Path
from urllib.parse import urlparse

from dronego.data.files import copy_layer_file
from dronego.data.retrieve import copy_role_to_folder, fetch_file
from dronego.files import write_json
from dronego.logs import setup_logging


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    params = snakemake.params
    layer = snakemake.wildcards.layer
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    if params.source == "mirror":
        record = copy_role_to_folder(params.mirror, layer, out)
    elif params.source == "files":
        record = copy_layer_file(params.layer_file, layer, out / f"{layer}.gpkg")
    else:
        name = Path(urlparse(params.location).path).name or f"{layer}.gpkg"
        record = fetch_file(params.location, out / name, layer, **params.http)
    write_json(out / "provenance.json", record)


main(snakemake)
