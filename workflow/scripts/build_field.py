"""Build the field GeoTIFF, its quick-look map and summary from the retrieved inputs."""

import logging

from dronego.data.destinations import locate_destinations, read_destinations
from dronego.data.field import (
    FieldSettings,
    build_field,
    field_summary,
    road_class_counts,
    write_field,
)
from dronego.data.retrieve import dataset_files, read_dataset_layer, read_provenance
from dronego.files import write_json
from dronego.logs import setup_logging
from dronego.plots.field import plot_field


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("build_field")
    settings = FieldSettings.from_config(snakemake.params.field, snakemake.params.bbox)
    inputs = snakemake.input
    layers = {name: name in inputs.keys() for name in ("land", "contours")}
    destinations = read_destinations(inputs.destinations)
    roads = read_dataset_layer(inputs.roads)
    field, diagnostics = build_field(
        settings,
        tiles=dataset_files(inputs.elevation),
        roads=roads,
        land=read_dataset_layer(inputs.land) if layers["land"] else None,
        contours=read_dataset_layer(inputs.contours) if layers["contours"] else None,
    )
    located = locate_destinations(destinations, field.grid, field.land, source=inputs.destinations)
    summary = field_summary(field, settings.weights, diagnostics)
    summary["road_classes"] = road_class_counts(roads, settings.weights)
    for row in summary["road_classes"]:
        if row["ways"] == 0:
            log.warning(
                "no road of class %s (weight %g) in the roads input: nothing carries its weight",
                row["class"],
                row["weight"],
            )
    summary["destinations"] = located[["id", "lat", "lon", "row", "col"]].to_dict(orient="records")
    summary["provenance"] = [
        read_provenance(inputs[name])
        for name in ("elevation", "roads", "land", "contours")
        if name in inputs.keys()
    ]
    write_field(field, snakemake.output.field)
    plot_field(
        field, located, snakemake.output.quicklook, title=f"DroneGo field: {snakemake.params.name}"
    )
    write_json(snakemake.output.summary, summary)
    log.info(
        "field %d x %d, %d land cells", field.grid.height, field.grid.width, summary["land_cells"]
    )


main(snakemake)
