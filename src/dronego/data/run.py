"""The field's entry point (docs/model.md section 2), with explicit paths: the field GeoTIFF
and its summary from the retrieved datasets and the destinations (rule build_field).

The quick-look map (results/field/field.png) is drawn by the caller from what
:func:`run_field` returns, with :func:`dronego.plots.field.plot_field`: ``plots`` imports
``data``, so ``data`` does not import it."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from dronego.data.destinations import locate_destinations, read_destinations
from dronego.data.field import (
    Field,
    FieldSettings,
    build_field,
    field_summary,
    road_class_counts,
    unweighted_road_classes,
    write_field,
)
from dronego.data.no_fly import read_no_fly, zone_masks
from dronego.data.retrieve import dataset_files, read_dataset_layer, read_provenance
from dronego.files import StrPath, write_json

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FieldInputs:
    """What the field is built from: the folders of the retrieve rules (each with its data
    files and provenance.json) for the elevation tiles, the OSM roads and, where the source
    has them, the land outline and the contour lines; the destinations CSV; and the no-fly
    zones' polygon file (config ``field.no_fly``), when there is one."""

    elevation: StrPath
    roads: StrPath
    destinations: StrPath
    land: StrPath | None = None
    contours: StrPath | None = None
    no_fly: StrPath | None = None

    def datasets(self) -> dict[str, StrPath]:
        """The retrieved folders given, by role, in the order of the summary's provenance."""
        folders = {
            "elevation": self.elevation,
            "roads": self.roads,
            "land": self.land,
            "contours": self.contours,
        }
        return {role: folder for role, folder in folders.items() if folder is not None}


@dataclass(frozen=True)
class FieldOutputs:
    """Where the field is written: the GeoTIFF with named bands and the summary (JSON)."""

    field: StrPath
    summary: StrPath

    @classmethod
    def in_folder(cls, folder: StrPath) -> FieldOutputs:
        """The workflow's names (results/field/) in ``folder``."""
        folder = Path(folder)
        return cls(field=folder / "field.tif", summary=folder / "summary.json")


@dataclass(frozen=True)
class FieldRun:
    """What :func:`run_field` computed: the field, the destinations located on it (x, y in
    the grid CRS, m; row, col) and the summary as written."""

    field: Field
    destinations: pd.DataFrame
    summary: dict[str, Any]


def run_field(inputs: FieldInputs, settings: FieldSettings, outputs: FieldOutputs) -> FieldRun:
    """Build the field (:func:`~dronego.data.field.build_field`) from ``inputs`` with
    ``settings`` (and the no-fly zones of ``inputs.no_fly``: a destination inside one is an
    error naming both), locate the destinations on it, warn of every road class of
    ``settings.weights`` that no way of the roads carries, and write ``outputs``: the field
    GeoTIFF and its summary (:func:`~dronego.data.field.field_summary`, with the resolved
    CRS and its rule, the land rule and landmasses, the road classes' counts, the classes of
    the roads that weigh nothing, the located destinations and the datasets' provenance)."""
    destinations = read_destinations(inputs.destinations)
    zones = read_no_fly(inputs.no_fly) if inputs.no_fly is not None else None
    roads = read_dataset_layer(inputs.roads)
    field, diagnostics = build_field(
        settings,
        tiles=dataset_files(inputs.elevation),
        roads=roads,
        land=read_dataset_layer(inputs.land) if inputs.land is not None else None,
        contours=read_dataset_layer(inputs.contours) if inputs.contours is not None else None,
        no_fly=zones,
    )
    labelled = (
        list(zip(zones["zone"].astype(str), zone_masks(zones, field.grid), strict=True))
        if zones is not None
        else []
    )
    located = locate_destinations(
        destinations,
        field.grid,
        field.land,
        source=str(inputs.destinations),
        no_fly=field.no_fly,
        zones=labelled,
    )
    summary = field_summary(field, settings.weights, diagnostics)
    summary["road_classes"] = road_class_counts(roads, settings.weights)
    summary["unweighted_road_classes"] = unweighted_road_classes(roads, settings.weights)
    for row in summary["road_classes"]:
        if row["ways"] == 0:
            log.warning(
                "no road of class %s (weight %g) in the roads input: nothing carries its weight",
                row["class"],
                row["weight"],
            )
    summary["destinations"] = located[["id", "lat", "lon", "row", "col"]].to_dict(orient="records")
    summary["provenance"] = [read_provenance(folder) for folder in inputs.datasets().values()]
    write_field(field, outputs.field)
    write_json(outputs.summary, summary)
    log.info(
        "field %d x %d, %d land cells", field.grid.height, field.grid.width, summary["land_cells"]
    )
    return FieldRun(field, located, summary)
