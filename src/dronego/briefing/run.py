"""A base's flight briefing with explicit paths (:func:`run_briefing`, rule write_briefings):
the PDF (:mod:`dronego.briefing.pdf`, page 1 :mod:`dronego.briefing.map`, tables
:mod:`dronego.briefing.tables`, the delivery timetable on a page of its own) and the zip
beside it (:mod:`dronego.briefing.bundle`)."""

from __future__ import annotations

import logging
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from dronego.briefing.bundle import (
    DELIVERY_FOLDER,
    PlanSet,
    base_kml,
    check_plans,
    delivery_plan_names,
    write_bundle,
)
from dronego.briefing.map import map_page, reach_box
from dronego.briefing.pdf import A4_LANDSCAPE_IN, Section, write_briefing_pdf
from dronego.briefing.tables import (
    base_deliveries,
    base_sorties,
    base_title,
    clock_text,
    container_table,
    delivery_day_table,
    delivery_facts_table,
    delivery_plans_table,
    delivery_table,
    reach_table,
    sortie_table,
)
from dronego.campaign.summary import first_day
from dronego.data.destinations import read_destinations
from dronego.data.field import read_field
from dronego.export.settings import MissionSettings
from dronego.files import StrPath
from dronego.fleet.reconnaissance import base_origin, sortie_budget_m
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.routes.reach import reach_cells

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BriefingInputs:
    """What a briefing reads: the field GeoTIFF, results/bases/bases.csv and
    base_destinations.csv, the config's destinations CSV, results/fleet/fleet.csv,
    results/containers/containers.csv, and a campaign's schedule.csv, windows.csv,
    sorties.parquet (routes), sorties.kml and missions folder (results/campaign/{source}/),
    and the delivery stage's schedule.csv, summary.csv and missions folder
    (results/delivery/)."""

    field: StrPath
    bases: StrPath
    assignment: StrPath
    destinations: StrPath
    fleet: StrPath
    containers: StrPath
    schedule: StrPath
    windows: StrPath
    sorties: StrPath
    kml: StrPath
    missions: StrPath
    delivery_schedule: StrPath
    delivery_summary: StrPath
    delivery_missions: StrPath


def briefing_budget_m(
    fleet: Fleet, mfd_km: float | None, reserve_share: float, max_speed_ms: float
) -> float:
    """The longest campaign sortie (m), by which the campaign judges a base's reach: the
    reconnaissance drone's :func:`~dronego.fleet.reconnaissance.sortie_budget_m` at its plans'
    speed (its own, at most ``max_speed_ms``, config ``missions.max_speed_ms``)."""
    drone = fleet.drones.loc[reconnaissance_drone(fleet)]
    speed_kmh = MissionSettings(max_speed_ms=float(max_speed_ms)).speed_ms(drone["speed_kmh"])
    return sortie_budget_m(mfd_km, fleet, reserve_share, 3.6 * speed_kmh)


def map_subtitle(
    source: str,
    windows: pd.DataFrame,
    day: pd.DataFrame,
    sorties: int,
    destinations: list[str],
    deliveries: int,
) -> str:
    """The map page's subtitle: the campaign ``source``, its first flying window (windows.csv),
    the first day's sorties ``day`` and drones, the base's ``sorties`` in all, its
    ``destinations`` and its ``deliveries`` (delivery sorties of every day)."""
    if len(windows):
        first = windows.sort_values("start_h").iloc[0]
        when = f"{clock_text(first['start_local'])} to {clock_text(first['end_local'])}"
    else:
        when = "no flying window"
    drones = day["drone"].nunique() if len(day) else 0
    return textwrap.fill(
        f"{source.capitalize()} campaign. First flying day ({when}): {len(day)} sorties by "
        f"{drones} reconnaissance drones; "
        f"the campaign flies {sorties} from this base (all in the zip). "
        f"Destinations: {', '.join(destinations) or 'none'}; {deliveries} delivery sorties "
        "over the horizon (timetable after the tables).",
        140,
    )


def campaign_sections(
    title: str, day: pd.DataFrame, container: pd.DataFrame, reach: pd.DataFrame
) -> list[Section]:
    """The briefing's first tables: the sorties of the first flying day (``day``,
    :func:`~dronego.briefing.tables.sortie_table`), the container's contents (``container``)
    and the delivery drone's reach to each destination (``reach``)."""
    return [
        Section(
            f"{title}: sorties of the first flying day ({len(day)})",
            sortie_table(day),
            "Times are local. new importance: road importance no earlier sortie films; reach "
            "filmed: share of the road importance within reach of all bases filmed once it "
            "has landed. Plans: plans/ in the zip.",
        ),
        Section("Container contents", container),
        Section(
            "Delivery drone's reach to each destination",
            reach,
            "distance: the path as flown (km); margin: how far the delivery sorties' reach (half "
            "their round trip at their load, the battery reserve kept) exceeds it (km).",
        ),
    ]


def delivery_sections(
    deliveries: pd.DataFrame, summary: pd.DataFrame, base: int, title: str
) -> list[Section]:
    """The briefing's delivery page: the timetable of every delivery sortie of ``base``
    (``deliveries``: its rows of results/delivery/schedule.csv,
    :func:`~dronego.briefing.tables.delivery_table`), starting a new page, then its days
    (results/delivery/summary.csv, :func:`~dronego.briefing.tables.delivery_day_table`)
    and its stock-out date, surge multiple and shortfalls
    (:func:`~dronego.briefing.tables.delivery_facts_table`), then the sorties' plan files
    (:func:`~dronego.briefing.tables.delivery_plans_table`)."""
    return [
        Section(
            f"{title}: delivery timetable ({len(deliveries)} sorties)",
            delivery_table(deliveries),
            "Local times, take-off from and landing back at the base. out km: the path as "
            "flown, loaded; back km: empty; margin km: range left on the sortie.",
            new_page=True,
        ),
        Section("Deliveries per day", delivery_day_table(summary, base)),
        Section("Stock, surge capacity and reach as flown", delivery_facts_table(summary, base)),
        Section(
            "Delivery plans",
            delivery_plans_table(deliveries),
            "QGroundControl plans: delivery/ in the zip. The plan out ends in a landing at the "
            "destination; the plan back starts from it.",
        ),
    ]


def run_briefing(
    base: int,
    inputs: BriefingInputs,
    pdf_path: StrPath,
    zip_path: StrPath,
    source: str = "planner",
    budget_m: float | None = None,
) -> dict:
    """Write the briefing of ``base`` to ``pdf_path`` and its zip to ``zip_path`` from the
    campaign of ``source`` (its files in ``inputs``): the PDF
    lists and maps the sorties of the campaign's first flying day
    (:func:`~dronego.campaign.summary.first_day`); the zip holds the plans of every sortie
    of the base in the schedule (every day), their KML and the PDF. The PDF's delivery page
    (:func:`delivery_sections`) lists the base's delivery sorties of every day, and the zip
    holds their plans under delivery/. A plan named but missing is an InputDataError naming
    it, before anything is written. Returns facts for the log: pages, sorties on the first
    day and in all, delivery sorties, the map's box (m, grid CRS), seconds.
    The map shows the road cells within reach of the base for sorties of ``budget_m`` metres
    (:func:`briefing_budget_m`; None: only what its sorties film), its sorties, the base and
    its destinations."""
    began = time.perf_counter()
    # matplotlib's PDF backend subsets fonts with fontTools, which logs every glyph at INFO
    logging.getLogger("fontTools").setLevel(logging.WARNING)
    field = read_field(inputs.field)
    bases = pd.read_csv(inputs.bases)
    assignment = pd.read_csv(inputs.assignment)
    destinations = read_destinations(inputs.destinations)
    schedule = pd.read_csv(inputs.schedule)
    windows = pd.read_csv(inputs.windows)
    routes = pd.read_parquet(inputs.sorties, columns=["plan", "route"]).set_index("plan")["route"]
    everything = base_sorties(schedule, base)
    day = base_sorties(first_day(schedule, windows), base)
    deliveries = base_deliveries(pd.read_csv(inputs.delivery_schedule), base)
    plan_sets = [
        PlanSet(inputs.missions, list(everything["plan"]), what="the campaign's schedule"),
        PlanSet(
            inputs.delivery_missions,
            delivery_plan_names(deliveries, str(inputs.delivery_schedule)),
            DELIVERY_FOLDER,
            "the delivery schedule",
        ),
    ]
    check_plans(plan_sets)
    row = bases.set_index("base").loc[int(base)]
    here = pd.Series({"base": int(base), "x": float(row["x"]), "y": float(row["y"])}, dtype=object)
    mine = destinations[
        destinations["id"].isin(assignment.loc[assignment["base"] == base, "destination"])
    ].copy()
    mine["x"], mine["y"] = field.grid.lonlat_to_xy(mine["lon"].to_numpy(), mine["lat"].to_numpy())
    points = np.vstack([[float(here["x"]), float(here["y"])], mine[["x", "y"]].to_numpy()])
    cells = [np.asarray(routes[p]) for p in everything["plan"]]
    if budget_m is not None:
        cells.append(reach_cells(field, base_origin(bases, base), budget_m))
    box = reach_box(field, cells, points)
    title = base_title(bases, base)
    subtitle = map_subtitle(
        source, windows, day, len(everything), list(mine["id"]), len(deliveries)
    )
    first_page = map_page(
        field,
        box,
        here,
        mine,
        day,
        [np.asarray(routes[p]) for p in day["plan"]],
        title,
        subtitle,
        A4_LANDSCAPE_IN,
    )
    sections = [
        *campaign_sections(
            title,
            day,
            container_table(pd.read_csv(inputs.containers), pd.read_csv(inputs.fleet), base),
            reach_table(assignment, destinations, base),
        ),
        *delivery_sections(deliveries, pd.read_csv(inputs.delivery_summary), base, title),
    ]
    pages = write_briefing_pdf(
        pdf_path, first_page, sections, footer=f"DroneGo flight briefing, {title}"
    )
    kml = base_kml(
        Path(inputs.kml).read_text(encoding="utf-8"),
        list(everything["plan"]),
        f"DroneGo {source} campaign, base {int(base)}",
    )
    names = write_bundle(zip_path, plan_sets, f"base_{int(base)}.kml", kml, pdf_path)
    facts = {
        "pages": pages,
        "first_day_sorties": len(day),
        "sorties": len(everything),
        "delivery_sorties": len(deliveries),
        "zip_entries": len(names),
        "box_m": box,
        "seconds": time.perf_counter() - began,
    }
    log.info("base %d: %s", base, ", ".join(f"{k} {v}" for k, v in facts.items()))
    return facts
