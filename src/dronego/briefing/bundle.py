"""The zip a base's team loads (results/briefings/base_{n}.zip): the base's QGroundControl
plans named by the campaign's schedule (under plans/) and by the delivery schedule (under
delivery/), its sorties' KML and the briefing PDF."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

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


#: Folder in the zip of the campaign's reconnaissance plans, and of the delivery plans.
RECONNAISSANCE_FOLDER = "plans"
DELIVERY_FOLDER = "delivery"


@dataclass(frozen=True)
class PlanSet:
    """Plan files to zip: their names ``plans`` in the folder ``missions``, zipped under
    ``folder/``; ``what`` names the table that lists them in an error."""

    missions: str | os.PathLike[str]
    plans: Sequence[str]
    folder: str = RECONNAISSANCE_FOLDER
    what: str = "the schedule"


def check_plans(plan_sets: Sequence[PlanSet]) -> None:
    """An :class:`~dronego.errors.InputDataError` naming every plan of ``plan_sets`` missing
    from its missions folder (and the folder and the table that names it); None when all
    are there."""
    for plan_set in plan_sets:
        folder = Path(plan_set.missions)
        missing = [p for p in plan_set.plans if not (folder / p).is_file()]
        if missing:
            raise InputDataError(
                f"{folder}: {plan_set.what} names plan(s) missing from the missions folder: "
                + ", ".join(missing)
            )


def delivery_plan_names(sorties: pd.DataFrame, what: str) -> list[str]:
    """The plan files of delivery sorties (rows of results/delivery/schedule.csv: out_plan
    and back_plan), each once, in the sorties' order, out before back. A sortie without a
    plan name is an :class:`~dronego.errors.InputDataError` naming ``what`` and its row."""
    names = []
    for i, row in enumerate(sorties.to_dict("records")):
        for column in ("out_plan", "back_plan"):
            name = row.get(column)
            if not isinstance(name, str) or not name:
                raise InputDataError(
                    f"{what}: row {i + 1} ({row.get('destination')}, day {row.get('day')}) "
                    f"has no {column}"
                )
            names.append(name)
    return list(dict.fromkeys(names))


def write_bundle(
    path: str | os.PathLike[str],
    plan_sets: Sequence[PlanSet],
    kml_name: str,
    kml: str,
    pdf: str | os.PathLike[str],
) -> list[str]:
    """Write the zip ``path`` atomically: the plan files of each of ``plan_sets`` under its
    folder (:class:`PlanSet`), the KML text ``kml`` as ``kml_name`` and the PDF ``pdf`` under
    its own name. A plan named but missing from its missions folder is an
    :class:`~dronego.errors.InputDataError` naming it (:func:`check_plans`; no zip is
    written). Returns the names in the zip."""
    check_plans(plan_sets)
    names = []
    with atomic_path(path) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as archive:
        for plan_set in plan_sets:
            for plan in plan_set.plans:
                name = f"{plan_set.folder}/{plan}"
                archive.write(Path(plan_set.missions) / plan, name)
                names.append(name)
        archive.writestr(kml_name, kml)
        archive.write(pdf, Path(pdf).name)
        names += [kml_name, Path(pdf).name]
    return names
