"""The per-base flight briefings (issues 23, 28): a toy campaign of two bases over two flying
days, written by the campaign's own writers, and a hand-made delivery schedule and summary;
each base's PDF is read back with pypdf (not the code that wrote it) and its zip with
zipfile."""

from __future__ import annotations

import json
import zipfile
from zoneinfo import ZoneInfo

import numpy as np
import pandas as pd
import pypdf
import pytest
from pyproj import CRS, Transformer

from dronego.briefing.pdf import ROWS_PER_PAGE, Section, layout
from dronego.briefing.run import BriefingInputs, run_briefing
from dronego.campaign.daylight import Clock, parse_start
from dronego.campaign.exports import campaign_records, schedule_table, write_campaign_routes
from dronego.campaign.pools import planner_pool
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.run import windows_table
from dronego.campaign.schedule import CampaignSettings, coverage_curve, schedule_campaign
from dronego.data.field import write_field
from dronego.errors import InputDataError
from dronego.export.flight import MissionSettings
from dronego.export.missions import PlanBuilder, kml_document
from dronego.files import write_json
from dronego.planner.plan import PlannerSettings, prepare

from helpers import square_loop, toy_field

#: Four road loops in the corners of a 30 x 30 toy; base 1 reaches the two northern ones,
#: base 2 the two southern ones (sorties of at most BUDGET m).
LOOPS = {
    **square_loop(2, 2, 6, 2.0),
    **square_loop(2, 22, 6, 1.0),
    **square_loop(22, 2, 6, 1.5),
    **square_loop(22, 22, 6, 1.2),
}
BASES = {1: (10, 14), 2: (20, 14)}
BUDGET = 4200.0
#: One sortie fits each flying window (6 minutes): one on each day for each base's drone.
WINDOWS = ((0.0, 0.1), (24.0, 24.1))


def lonlat(grid, x, y):
    back = Transformer.from_crs(CRS.from_user_input(grid.crs), "EPSG:4326", always_xy=True)
    return back.transform(x, y)


#: (base, drone, day) of each delivery sortie of :data:`DELIVERIES`, which names its plans.
DELIVERY_KEYS = [(1, 1, 1), (1, 2, 1), (1, 1, 2), (1, 2, 2), (2, 1, 1), (2, 1, 2)]


def write_toy_campaign(folder):
    """The files a briefing reads, made by the campaign's own functions on the toy."""
    field = toy_field(30, LOOPS)
    # a no-fly zone west of the bases, away from the loops and the routes to them
    field.land[14:17, 3:6] = 0
    field.no_fly[14:17, 3:6] = 1
    grid = field.grid
    write_field(field, folder / "field.tif")
    clock = Clock(parse_start("2017-09-21T06:00", ZoneInfo("America/Puerto_Rico")))
    settings = CampaignSettings(24.1, 30.0, 79.0, WINDOWS, clock)
    planner = PlannerSettings(
        budget_m=BUDGET, time_limit_s=30, iteration_limit=300, seed=3, progress_s=()
    )
    pools = {
        b: planner_pool(prepare(field, origin, planner), 2, planner, field.land.size)[0]
        for b, origin in BASES.items()
    }
    importance = field.importance.ravel().astype(float)
    schedule, routes = schedule_campaign(pools, {1: 1, 2: 1}, importance, 30, settings)
    curve = coverage_curve(schedule, routes, importance, 30, campaign_scopes(field, BASES, BUDGET))
    table = schedule_table(schedule, curve, "planner", "B")
    plans, _, placemarks, _ = campaign_records(
        PlanBuilder(field, MissionSettings()), table, routes, 20.0
    )
    table.to_csv(folder / "schedule.csv", index=False)
    windows_table(settings).to_csv(folder / "windows.csv", index=False)
    write_campaign_routes(table, routes, folder / "sorties.parquet")
    (folder / "sorties.kml").write_text(kml_document("DroneGo planner campaign", placemarks))
    for name, plan in plans.items():
        write_json(folder / "missions" / name, plan)
    rows = []
    for b, (r, c) in BASES.items():
        x = grid.transform.c + (c + 0.5) * grid.cell_size
        y = grid.transform.f - (r + 0.5) * grid.cell_size
        lon, lat = lonlat(grid, x, y)
        rows.append({"base": b, "lat": lat, "lon": lon, "x": x, "y": y, "row": r, "col": c})
    pd.DataFrame(rows).to_csv(folder / "bases.csv", index=False)
    points = {"NORTH": (600.0, 2500.0), "SOUTH": (1500.0, 500.0)}
    destinations = []
    for name, (x, y) in points.items():
        lon, lat = lonlat(grid, x, y)
        destinations.append(
            {
                "id": name,
                "name": f"{name.title()} clinic",
                "lat": lat,
                "lon": lon,
                "MED1": 1,
                "MED2": 0,
                "MED3": 2,
            }
        )
    pd.DataFrame(destinations).to_csv(folder / "destinations.csv", index=False)
    pd.DataFrame(
        {
            "destination": ["NORTH", "SOUTH"],
            "base": [1, 2],
            "distance_km": [1.2, 1.6],
            "delivery_drone": ["B", "F"],
            "margin_round_trip_km": [15.6, 0.4],
            "status": ["reachable", "reachable (tight: 0.40 km margin)"],
        }
    ).to_csv(folder / "base_destinations.csv", index=False)
    pd.DataFrame(
        {
            "base": [1, 1, 2],
            "drone": ["B", "H", "F"],
            "role": ["delivery+reconnaissance", "tethered", "delivery"],
            "count": [2, 1, 3],
        }
    ).to_csv(folder / "fleet.csv", index=False)
    pd.DataFrame(
        {
            "base": [1, 2],
            "MED1_per_day": [1.0, 0.0],
            "MED1": [300, 0],
            "unplaced_drones": ["", ""],
            "fill_ratio": [0.9, 0.5],
            "supporting_days": [300, 0],
        }
    ).to_csv(folder / "containers.csv", index=False)
    write_toy_deliveries(folder)
    return table


#: The hand-made delivery schedule: base 1 (drone B, shared with the reconnaissance) flies
#: NORTH's day in two sorties each day, base 2 (drone F) SOUTH's in one.
DELIVERIES = pd.DataFrame(
    {
        "day": [1, 1, 2, 2, 1, 2],
        "date": [f"2017-09-2{d}" for d in (1, 1, 2, 2, 1, 2)],
        "base": [1, 1, 1, 1, 2, 2],
        "drone": [1, 2, 1, 2, 1, 1],
        "drone_type": ["B", "B", "B", "B", "F", "F"],
        "sortie": [1, 1, 2, 2, 1, 2],
        "destination": ["NORTH", "NORTH", "NORTH", "NORTH", "SOUTH", "SOUTH"],
        "packages": ["MED1:1", "MED3:2", "MED1:1", "MED3:2", "MED1:1;MED3:2", "MED1:1;MED3:2"],
        "load_lb": [2.0, 4.5, 2.0, 4.5, 6.5, 6.5],
        "takeoff_h": [0.0, 0.0, 24.0, 24.0, 0.25, 24.25],
        "arrival_h": [0.1, 0.1, 24.1, 24.1, 0.4, 24.4],
        "departure_h": [0.27, 0.27, 24.27, 24.27, 0.57, 24.57],
        "landing_h": [0.37, 0.37, 24.37, 24.37, 0.72, 24.72],
        "takeoff_local": [
            "2017-09-21T06:00:00-04:00",
            "2017-09-21T06:00:00-04:00",
            "2017-09-22T06:00:00-04:00",
            "2017-09-22T06:00:00-04:00",
            "2017-09-21T06:15:00-04:00",
            "2017-09-22T06:15:00-04:00",
        ],
        "landing_local": [
            "2017-09-21T06:22:12-04:00",
            "2017-09-21T06:22:12-04:00",
            "2017-09-22T06:22:12-04:00",
            "2017-09-22T06:22:12-04:00",
            "2017-09-21T06:43:12-04:00",
            "2017-09-22T06:43:12-04:00",
        ],
        "path_km": [1.234, 1.234, 1.234, 1.234, 1.987, 1.987],
        "back_km": [1.25, 1.25, 1.25, 1.25, 2.004, 2.004],
        "margin_km": [20.456, 15.0, 20.456, 15.0, 0.4, 0.4],
        "out_plan": [f"b{b}_d{d}_day{n}_out.plan" for b, d, n in DELIVERY_KEYS],
        "back_plan": [f"b{b}_d{d}_day{n}_back.plan" for b, d, n in DELIVERY_KEYS],
    }
)
#: Base 1's two flying days, then base 2's: EAST (a third destination) is out of its reach.
DELIVERY_SUMMARY = pd.DataFrame(
    {
        "base": [1, 1, 2, 2],
        "day": [1, 2, 1, 2],
        "date": ["2017-09-21", "2017-09-22", "2017-09-21", "2017-09-22"],
        "delivery_drone": ["B", "B", "F", "F"],
        "drones": [2, 2, 1, 1],
        "sorties": [2, 2, 1, 1],
        "drone_hours": [0.74, 0.74, 0.47, 0.47],
        "first_takeoff_local": ["2017-09-21T06:00:00-04:00", "2017-09-22T06:00:00-04:00"] * 2,
        "latest_landing_local": [
            "2017-09-21T06:22:12-04:00",
            "2017-09-22T06:22:12-04:00",
            "2017-09-21T06:43:12-04:00",
            "2017-09-22T06:43:12-04:00",
        ],
        "worst_margin_km": [15.0, 15.0, 0.4, 0.4],
        "surge_multiple": [7, 6, 3, 3],
        "supporting_days": [300, 300, 0, 0],
        "stock_out_date": ["2018-07-18", "2018-07-18", "2017-09-21", "2017-09-21"],
        "shortfalls": ["", "", "EAST:1.234", "EAST:1.234"],
        "shared": [True, True, False, False],
    }
)


def write_toy_deliveries(folder):
    """The delivery stage's files: schedule.csv, summary.csv and a missions folder holding
    one small JSON document per plan named (its own name inside, so that each is told apart)."""
    DELIVERIES.to_csv(folder / "delivery_schedule.csv", index=False)
    DELIVERY_SUMMARY.to_csv(folder / "delivery_summary.csv", index=False)
    for name in [*DELIVERIES["out_plan"], *DELIVERIES["back_plan"]]:
        write_json(folder / "delivery_missions" / name, {"fileType": "Plan", "name": name})


def inputs_in(folder):
    return BriefingInputs(
        field=folder / "field.tif",
        bases=folder / "bases.csv",
        assignment=folder / "base_destinations.csv",
        destinations=folder / "destinations.csv",
        fleet=folder / "fleet.csv",
        containers=folder / "containers.csv",
        schedule=folder / "schedule.csv",
        windows=folder / "windows.csv",
        sorties=folder / "sorties.parquet",
        kml=folder / "sorties.kml",
        missions=folder / "missions",
        delivery_schedule=folder / "delivery_schedule.csv",
        delivery_summary=folder / "delivery_summary.csv",
        delivery_missions=folder / "delivery_missions",
    )


@pytest.fixture(scope="module")
def briefings(tmp_path_factory):
    """The toy campaign's files and each base's briefing: {base: (pdf, zip)}."""
    folder = tmp_path_factory.mktemp("briefing")
    table = write_toy_campaign(folder)
    out = {}
    for base in BASES:
        pdf, bundle = folder / f"base_{base}.pdf", folder / f"base_{base}.zip"
        run_briefing(base, inputs_in(folder), pdf, bundle)
        out[base] = (pdf, bundle)
    return folder, table, out


def test_the_toy_campaign_flies_each_base_on_both_days(briefings):
    _, table, _ = briefings
    # what the briefing tests below rely on: every base flies on day 1 and on day 2
    for base in BASES:
        own = table[table["base"] == base]
        assert (own["takeoff_h"] < 1).sum() >= 1 and (own["takeoff_h"] >= 24).sum() >= 1


def test_the_pdf_names_the_base_and_lists_the_first_days_sorties_on_page_2(briefings):
    _, table, out = briefings
    for base, (pdf, _) in out.items():
        reader = pypdf.PdfReader(pdf)
        # the map, every (short) campaign table on page 2, the deliveries on a page of their own
        assert len(reader.pages) == 3
        assert reader.pages[0].mediabox.width > reader.pages[0].mediabox.height  # landscape
        first = reader.pages[0].extract_text()
        assert f"Base {base} —" in first
        assert "no-fly zone" in first.splitlines()  # the map's legend entry of the zone
        page2 = reader.pages[1].extract_text()
        own = table[table["base"] == base]
        day1 = own.loc[own["takeoff_h"] < 24, "plan"].tolist()
        later = own.loc[own["takeoff_h"] >= 24, "plan"].tolist()
        assert page2.count(".plan") == len(day1) > 0
        assert all(p in page2 for p in day1) and not any(p in page2 for p in later)
        others = table.loc[table["base"] != base, "plan"]
        assert not any(p in page2 for p in others)
        # the container and the reach tables follow on the same page
        assert "Container contents" in page2 and "reach to each destination" in page2


def test_the_zip_holds_every_plan_of_the_base_its_kml_and_the_pdf(briefings):
    folder, table, out = briefings
    for base, (pdf, bundle) in out.items():
        plans = table.loc[table["base"] == base, "plan"].tolist()
        own = DELIVERIES[DELIVERIES["base"] == base]
        delivered = {*own["out_plan"], *own["back_plan"]}
        assert len(delivered) == 2 * len(own) > 0
        with zipfile.ZipFile(bundle) as archive:
            names = set(archive.namelist())
            assert names == {f"plans/{p}" for p in plans} | {f"delivery/{p}" for p in delivered} | {
                f"base_{base}.kml",
                pdf.name,
            }
            for p in delivered:
                assert json.loads(archive.read(f"delivery/{p}")) == {"fileType": "Plan", "name": p}
            for p in plans:
                assert json.loads(archive.read(f"plans/{p}")) == json.loads(
                    (folder / "missions" / p).read_text()
                )
            kml = archive.read(f"base_{base}.kml").decode()
            assert archive.read(pdf.name) == pdf.read_bytes()
        assert kml.count("<Placemark>") == len(plans)
        for p in plans:
            assert f"<name>{p.removesuffix('.plan')}</name>" in kml
        # the placemarks as the campaign's KML has them, coordinates and all
        campaign = (folder / "sorties.kml").read_text()
        for mark in kml.split("<Placemark>")[1:]:
            assert "<Placemark>" + mark.split("</Placemark>")[0] in campaign


def test_a_plan_missing_from_the_missions_folder_is_an_error_naming_it(briefings, tmp_path):
    folder, table, _ = briefings
    missions = tmp_path / "missions"
    missions.mkdir()
    plans = table.loc[table["base"] == 1, "plan"].tolist()
    for p in plans[1:]:
        (missions / p).write_bytes((folder / "missions" / p).read_bytes())
    inputs = inputs_in(folder)
    inputs = BriefingInputs(**{**inputs.__dict__, "missions": missions})
    with pytest.raises(InputDataError, match=plans[0]):
        run_briefing(1, inputs, tmp_path / "base_1.pdf", tmp_path / "base_1.zip")
    assert not (tmp_path / "base_1.zip").exists()


def delivery_page(pdf) -> tuple[int, str]:
    """(number, text) of the one page of ``pdf`` whose text holds the delivery timetable."""
    pages = [(i + 1, page.extract_text()) for i, page in enumerate(pypdf.PdfReader(pdf).pages)]
    found = [(i, text) for i, text in pages if "delivery timetable" in text]
    assert len(found) == 1, [i for i, _ in found]
    return found[0]


def test_the_pdf_has_a_delivery_timetable_page_of_the_bases_sorties(briefings):
    _, _, out = briefings
    # what each base's page must say, written out by hand from DELIVERIES and DELIVERY_SUMMARY
    expected = {
        1: [
            "Base 1 — ",
            "delivery timetable (4 sorties)",
            "21 Sep 06:00",
            "21 Sep 06:22",
            "22 Sep 06:00",
            "B #1",
            "B #2",
            "1 MED1",
            "2 MED3",
            "4.5",
            "1.23",
            "1.25",
            "20.46",
            "15.00",
            "b1_d1_day1_out.plan b1_d1_day1_back.plan",
            "b1_d2_day2_out.plan b1_d2_day2_back.plan",
            "Deliveries per day",
            "0.74",
            "7x",
            "6x",
            "B (also the reconnaissance drone)",
            "2018-07-18 (300.0 days of demand from campaign.start)",
            "6x the daily demand",
        ],
        2: [
            "delivery timetable (2 sorties)",
            "21 Sep 06:15",
            "22 Sep 06:43",
            "F #1",
            "1 MED1, 2 MED3",
            "6.5",
            "1.99",
            "2.00",
            "0.40",
            "b2_d1_day2_out.plan b2_d1_day2_back.plan",
            "3x the daily demand",
            "2017-09-21 (0.0 days of demand",
            "EAST 1.23 km short",
        ],
    }
    for base, (pdf, _) in out.items():
        number, text = delivery_page(pdf)
        assert number == 3  # a page of its own, after the campaign's tables
        flat = " ".join(text.split())
        for piece in expected[base]:
            assert piece in flat, (base, piece)
        # every sortie's two plans listed, once, and none of the other base's
        assert flat.count(".plan") == 2 * (DELIVERIES["base"] == base).sum()
        other = DELIVERIES.loc[DELIVERIES["base"] != base, "out_plan"]
        assert not any(p in flat for p in other)
        assert "Container contents" not in flat
    assert "out of reach as flown none" in " ".join(delivery_page(out[1][0])[1].split())


def test_a_missing_delivery_plan_fails_naming_it_before_anything_is_written(briefings, tmp_path):
    folder, _, _ = briefings
    missions = tmp_path / "delivery_missions"
    missions.mkdir()
    own = DELIVERIES[DELIVERIES["base"] == 2]
    for name in [*own["out_plan"], *own["back_plan"]]:
        if name != "b2_d1_day2_back.plan":
            (missions / name).write_bytes((folder / "delivery_missions" / name).read_bytes())
    inputs = BriefingInputs(**{**inputs_in(folder).__dict__, "delivery_missions": missions})
    with pytest.raises(InputDataError, match=r"delivery schedule names .*b2_d1_day2_back\.plan"):
        run_briefing(2, inputs, tmp_path / "base_2.pdf", tmp_path / "base_2.zip")
    assert not (tmp_path / "base_2.pdf").exists() and not (tmp_path / "base_2.zip").exists()


def test_a_delivery_sortie_without_a_plan_name_is_named(briefings, tmp_path):
    folder, _, _ = briefings
    broken = DELIVERIES.copy()
    broken.loc[4, "back_plan"] = ""
    broken.to_csv(tmp_path / "schedule.csv", index=False)
    inputs = BriefingInputs(
        **{**inputs_in(folder).__dict__, "delivery_schedule": tmp_path / "schedule.csv"}
    )
    with pytest.raises(InputDataError, match=r"row 1 \(SOUTH, day 1\) has no back_plan"):
        run_briefing(2, inputs, tmp_path / "base_2.pdf", tmp_path / "base_2.zip")


def test_a_section_marked_new_page_starts_one_though_it_fits():
    short = pd.DataFrame({"item": ["a", "b"]})
    pages = layout([Section("one", short), Section("two", short, new_page=True)])
    assert [[h for h, _, _ in page] for page in pages] == [["one"], ["two"]]
    # first of all, it opens no empty page
    alone = layout([Section("two", short, new_page=True), Section("three", short)])
    assert [[h for h, _, _ in page] for page in alone] == [["two", "three"]]


def test_long_tables_go_on_over_pages_and_the_first_starts_page_2():
    sorties = pd.DataFrame({"plan": [f"p{i}" for i in range(75)]})
    short = pd.DataFrame({"item": ["a", "b", "c"]})
    pages = layout([Section("sorties", sorties, "note"), Section("container", short)])
    assert pages[0][0][0] == "sorties"
    rows = [
        r
        for page in pages
        for heading, chunk, _ in page
        if heading.startswith("sorties")
        for r in chunk["plan"]
    ]
    assert rows == sorties["plan"].tolist()
    for page in pages:
        used = sum(max(len(chunk), 1) + 3 + bool(note) for _, chunk, note in page)
        assert used <= ROWS_PER_PAGE
    # a short table is not split: it goes whole on the next page when it does not fit
    container = [
        (i, len(c)) for i, page in enumerate(pages) for h, c, _ in page if h.startswith("container")
    ]
    assert len(container) == 1 and container[0][1] == 3
    assert [h for page in pages for h, _, _ in page].count("sorties (continued)") == len(
        [p for p in pages if any(h.startswith("sorties") for h, _, _ in p)]
    ) - 1


def test_the_sortie_rows_keep_the_schedules_times_and_order(briefings):
    from dronego.briefing.tables import base_sorties, sortie_table

    _, table, _ = briefings
    rows = sortie_table(base_sorties(table, 1))
    own = table[table["base"] == 1].sort_values("takeoff_h")
    assert rows["plan file"].tolist() == own["plan"].tolist()
    assert rows["order"].tolist() == [str(i) for i in range(1, len(own) + 1)]
    first = pd.Timestamp(own["takeoff_local"].iloc[0])
    assert rows["take-off"].iloc[0] == first.strftime("%d %b %H:%M") == "21 Sep 06:00"
    assert np.allclose(rows["length km"].astype(float), own["length_km"].round(1))


def test_a_base_with_no_sortie_on_the_first_day_still_gets_its_briefing(briefings, tmp_path):
    folder, table, _ = briefings
    # a first window in which nothing takes off: an empty sortie table, every plan zipped
    pd.DataFrame({"start_h": [0.5], "end_h": [0.6], "start_local": [""], "end_local": [""]}).to_csv(
        tmp_path / "windows.csv", index=False
    )
    inputs = BriefingInputs(**{**inputs_in(folder).__dict__, "windows": tmp_path / "windows.csv"})
    facts = run_briefing(1, inputs, tmp_path / "base_1.pdf", tmp_path / "base_1.zip")
    assert facts["first_day_sorties"] == 0
    page2 = pypdf.PdfReader(tmp_path / "base_1.pdf").pages[1].extract_text()
    assert ".plan" not in page2 and "none" in page2
    with zipfile.ZipFile(tmp_path / "base_1.zip") as archive:
        zipped = {n for n in archive.namelist() if n.startswith("plans/")}
    assert zipped == {f"plans/{p}" for p in table.loc[table["base"] == 1, "plan"]}


def test_the_map_is_zoomed_to_the_bases_reach_for_the_campaigns_sortie_budget(briefings, tmp_path):
    from dronego.routes.reach import reach_cells

    folder, _, _ = briefings
    field = toy_field(30, LOOPS)
    # sorties of 8 km reach all four loops from base 1: its map must hold them all, though
    # its sorties film only the two northern loops
    facts = run_briefing(
        1, inputs_in(folder), tmp_path / "a.pdf", tmp_path / "a.zip", budget_m=8000.0
    )
    xmin, ymin, xmax, ymax = facts["box_m"]
    rows, cols = np.divmod(reach_cells(field, BASES[1], 8000.0), 30)
    t = field.grid.transform
    x, y = t.c + (cols + 0.5) * t.a, t.f + (rows + 0.5) * t.e
    assert len(x) == len(LOOPS)
    assert (xmin <= x).all() and (x <= xmax).all() and (ymin <= y).all() and (y <= ymax).all()
    # without the budget the map holds only what its sorties film (and the base, its
    # destinations): not the southern loops
    alone = run_briefing(1, inputs_in(folder), tmp_path / "b.pdf", tmp_path / "b.zip")["box_m"]
    assert alone[1] > y.min()


def test_the_briefings_budget_is_the_campaigns():
    """The budget the map's reach is judged by is the campaign's (plan_campaign's), the
    speed cap included (drone B's 79 km/h is above the default cap of 20 m/s)."""
    import yaml

    from dronego.briefing.run import briefing_budget_m
    from dronego.campaign.inputs import CampaignRunSettings
    from dronego.fleet.tables import read_fleet_folder

    from helpers import ROOT

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    fleet = read_fleet_folder(ROOT / "config" / "fleet")
    mfd_km, share = config["walks"]["mfd_km"], config["planner"]["reserve_share"]
    budgets = []
    for cap in (config["missions"]["max_speed_ms"], 5.0):
        missions = {**config["missions"], "max_speed_ms": cap}
        expected = CampaignRunSettings.from_config(
            config["campaign"],
            config["planner"],
            mfd_km,
            fleet,
            missions,
            bbox=config["region"]["bbox"],
        ).budget_m
        budgets.append(briefing_budget_m(fleet, mfd_km, share, cap))
        assert budgets[-1] == pytest.approx(expected)
    assert budgets[1] < budgets[0]


def test_the_stock_out_text_says_unknown_without_a_date():
    from dronego.briefing.tables import stock_text

    assert stock_text("2017-10-05", 14.24) == "2017-10-05 (14.2 days of demand from campaign.start)"
    assert stock_text(float("nan"), float("nan")) == "unknown" == stock_text("", 3.0)
