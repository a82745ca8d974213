"""The delivery stage end to end (docs/model.md section 13) on the shared run of
config/test.yaml: the schedule, the plans, the summary, the timelines and the campaign agree with
one another and with the inputs, each checked from the files alone (the demand from the
destinations CSV, times against the windows, plans read back by MAVSDK)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from matplotlib.image import imread

from helpers import ROOT
from plan_reader import MavsdkReader, check_flight

TURNAROUND_H = 0.5  # campaign.turnaround_min
UNLOAD_H = 10 / 60  # delivery.unload_min


@pytest.fixture(scope="module")
def delivery(shared_run):
    folder = shared_run / "results/delivery"
    return {
        "schedule": pd.read_csv(folder / "schedule.csv"),
        "summary": pd.read_csv(folder / "summary.csv"),
        "plans": pd.read_csv(folder / "missions/plans.csv"),
        "folder": folder,
    }


def test_every_day_every_destination_gets_its_demand(shared_run, delivery):
    config = yaml.safe_load((ROOT / "config/test.yaml").read_text())
    demand = pd.read_csv(ROOT / config["destinations"]).set_index("id")
    schedule, summary = delivery["schedule"], delivery["summary"]
    short = {
        part.split(":")[0]
        for text in summary["shortfalls"].dropna().astype(str)
        for part in str(text).split(";")
        if part
    }
    for day, rows in schedule.groupby("day"):
        for dest in demand.index:
            got = {"MED1": 0, "MED2": 0, "MED3": 0}
            for text in rows.loc[rows["destination"] == dest, "packages"]:
                for part in text.split(";"):
                    name, count = part.split(":")
                    got[name] += int(count)
            want = {} if dest in short else demand.loc[dest, ["MED1", "MED2", "MED3"]].to_dict()
            assert {k: v for k, v in got.items() if v} == {
                k: int(v) for k, v in want.items() if v
            }, (day, dest)
    drones = pd.read_csv(ROOT / "config/fleet/drones.csv").set_index("drone")
    for row in schedule.itertuples():
        assert row.load_lb <= drones.loc[row.drone_type, "payload_lb"]


def test_sorties_keep_the_drones_timeline_and_the_windows(shared_run, delivery):
    schedule = delivery["schedule"]
    windows = pd.read_csv(shared_run / "results/campaign/planner/windows.csv")
    fleet = pd.read_csv(shared_run / "results/fleet/fleet.csv")
    for row in schedule.itertuples():
        inside = (windows["start_h"] <= row.takeoff_h + 1e-9) & (
            row.landing_h <= windows["end_h"] + 1e-9
        )
        assert inside.any(), row
        assert row.departure_h - row.arrival_h == pytest.approx(UNLOAD_H, abs=1e-3)
        assert row.takeoff_h < row.arrival_h < row.departure_h < row.landing_h
        own = fleet[(fleet["base"] == row.base) & fleet["role"].str.contains("delivery")].iloc[0]
        flying = own["count"] / (own["role"].count("+") + 1) / 2  # fleet.spares_factor
        assert 1 <= row.drone <= max(1, flying)  # no spare flies
    for _, rows in schedule.groupby(["base", "drone"]):
        rows = rows.sort_values("takeoff_h")
        gaps = rows["takeoff_h"].to_numpy()[1:] - rows["landing_h"].to_numpy()[:-1]
        assert (gaps >= TURNAROUND_H - 1e-3).all()


def test_the_campaign_never_flies_a_shared_drone_in_its_delivery_slots(shared_run, delivery):
    campaign = pd.read_csv(shared_run / "results/campaign/planner/schedule.csv")
    schedule, summary = delivery["schedule"], delivery["summary"]
    shared = set(summary.loc[summary["shared"].astype(bool), "base"])
    assert shared, "the test region's base delivers with its reconnaissance drone B"
    for row in schedule[schedule["base"].isin(shared)].itertuples():
        mine = campaign[(campaign["base"] == row.base) & (campaign["drone"] == row.drone)]
        clear = (mine["landing_h"] + TURNAROUND_H <= row.takeoff_h + 1e-6) | (
            row.landing_h + TURNAROUND_H <= mine["takeoff_h"] + 1e-6
        )
        assert clear.all(), (row, mine[~clear])
    assert len(campaign), "the campaign still flies in the time the deliveries leave"


def test_the_plans_fly_the_paths_the_range_check_measured(shared_run, delivery):
    from dronego.data.field import read_field
    from dronego.export.flight import MissionSettings
    from dronego.routes.flown import FlownPaths

    schedule, plans = delivery["schedule"], delivery["plans"].set_index("plan")
    assignment = pd.read_csv(shared_run / "results/bases/base_destinations.csv")
    bases = pd.read_csv(shared_run / "results/bases/bases.csv").set_index("base")
    field = read_field(shared_run / "results/field/field.tif")
    destinations = pd.read_csv(ROOT / "config/test/destinations.csv").set_index("id")
    width = field.grid.width
    reader = MavsdkReader()
    try:
        for row in schedule.drop_duplicates(["base", "destination"]).itertuples():
            out = plans.loc[row.out_plan]
            assert out["length_m"] / 1000 == pytest.approx(row.path_km, abs=1e-3)
            mine = assignment[assignment["destination"] == row.destination].iloc[0]
            assert mine["distance_km"] == pytest.approx(row.path_km, abs=1e-3)
            base = bases.loc[row.base]
            dest = destinations.loc[row.destination]
            r, c = field.grid.rowcol(*field.grid.lonlat_to_xy(dest["lon"], dest["lat"]))
            route = FlownPaths(field, int(r) * width + int(c), MissionSettings()).route(
                int(base["row"]) * width + int(base["col"])
            )
            read = reader.read(delivery["folder"] / "missions" / row.out_plan)
            check_flight(read, field, route, speed_ms=20.0, end="land")
            back = reader.read(delivery["folder"] / "missions" / row.back_plan)
            check_flight(back, field, route[::-1], speed_ms=20.0, end="land")
    finally:
        reader.close()


def test_summary_and_timelines_agree_with_the_schedule(shared_run, delivery):
    schedule, summary = delivery["schedule"], delivery["summary"]
    counts = schedule.groupby(["base", "day"]).size()
    for row in summary.itertuples():
        assert row.sorties == counts.get((row.base, row.day), 0)
        rows = schedule[(schedule["base"] == row.base) & (schedule["day"] == row.day)]
        assert row.drone_hours == pytest.approx((rows["landing_h"] - rows["takeoff_h"]).sum())
        assert row.worst_margin_km == pytest.approx(rows["margin_km"].min(), abs=1e-4)
        assert row.surge_multiple >= 1  # a day's demand fits the day
        assert str(row.stock_out_date) > str(row.date)
    for base in pd.read_csv(shared_run / "results/bases/bases.csv")["base"]:
        image = imread(delivery["folder"] / f"timelines/base_{base}.png")
        assert image[..., :3].std() > 0.02
    assert np.isfinite(summary["supporting_days"]).all()
