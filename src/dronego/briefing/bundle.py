"""The zip a base's team loads (results/briefings/base_{n}.zip): the base's QGroundControl
plans named by the schedule, its sorties' KML and the briefing PDF."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from dronego.errors import InputDataError
from dronego.export.missions import kml_document
from dronego.files import atomic_path

KML_NS = {"kml": "http://www.opengis.net/kml/2.2"}


def read_placemarks(kml: str) -> list[tuple[str, str, np.ndarray]]:
    """The (name, description, waypoints) routes of a KML document that
    :func:`~dronego.export.missions.kml_document` wrote; waypoints (lat, lon, altitude m)."""
    root = ET.fromstring(kml)
    routes = []
    for mark in root.iterfind(".//kml:Placemark", KML_NS):
        name = mark.findtext("kml:name", "", KML_NS)
        description = mark.findtext("kml:description", "", KML_NS)
        coords = mark.findtext(".//kml:coordinates", "", KML_NS).split()
        lon_lat_alt = np.array([[float(v) for v in c.split(",")] for c in coords]).reshape(-1, 3)
        routes.append((name, description, lon_lat_alt[:, [1, 0, 2]]))
    return routes


def base_kml(kml: str, plans: Sequence[str], name: str) -> str:
    """A KML document ``name`` of the placemarks of a campaign's KML (``kml``, one placemark
    per sortie named after its plan file without .plan) whose plans are ``plans``, in the
    order of ``plans``, written by the campaign's own writer. A plan without a placemark is
    an :class:`~dronego.errors.InputDataError` naming it."""
    marks = {m[0]: m for m in read_placemarks(kml)}
    missing = [p for p in plans if p.removesuffix(".plan") not in marks]
    if missing:
        raise InputDataError(f"the campaign's KML has no placemark for {', '.join(missing)}")
    return kml_document(name, [marks[p.removesuffix(".plan")] for p in plans])


def write_bundle(
    path: str | os.PathLike[str],
    missions: str | os.PathLike[str],
    plans: Sequence[str],
    kml_name: str,
    kml: str,
    pdf: str | os.PathLike[str],
) -> list[str]:
    """Write the zip ``path`` atomically: the plan files ``plans`` of the folder ``missions``
    under ``plans/``, the KML text ``kml`` as ``kml_name`` and the PDF ``pdf`` under its own
    name. A plan named but missing from ``missions`` is an
    :class:`~dronego.errors.InputDataError` naming it (and no zip is written). Returns the
    names in the zip."""
    folder = Path(missions)
    missing = [p for p in plans if not (folder / p).is_file()]
    if missing:
        raise InputDataError(
            f"{folder}: the schedule names plan(s) missing from the missions folder: "
            + ", ".join(missing)
        )
    names = []
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as archive:
        for plan in plans:
            archive.write(folder / plan, f"plans/{plan}")
            names.append(f"plans/{plan}")
        archive.writestr(kml_name, kml)
        archive.write(pdf, Path(pdf).name)
        names += [kml_name, Path(pdf).name]
    return names
