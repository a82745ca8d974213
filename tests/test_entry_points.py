"""The stages' entry points called with explicit paths on a small field: the planner
(run_planner), the campaign's pools (run_sorties) and the campaign (run_campaign)."""

import json
from dataclasses import replace

import geopandas as gpd
import numpy as np
import pandas as pd
import pytest
import shapely

from dronego.campaign.inputs import CampaignRunSettings, SortieSettings
from dronego.campaign.run import CampaignOutputs, run_campaign, run_sorties
from dronego.data.field import write_field
from dronego.errors import ConfigError, InputDataError
from dronego.export.flight import MissionSettings
from dronego.planner.plan import PlannerSettings
from dronego.planner.run import run_distances, run_planner
from dronego.routes.geometry import route_cells

from helpers import MISSIONS, small_field

PLANNER = {
    "routes": None,
    "reserve_share": 0.1,
    "time_limit_s": 60,
    "iteration_limit": 50,
    "exact_radius_m": 3000,
    "progress_s": [100],
}
CAMPAIGN = {
    "hours": 2,
    "turnaround_min": 30,
    "method": "joint",
    "time_limit_s": 60,
    "iteration_limit": 50,
    "targets": [0.5],
}
MFD_KM = 2.5


def _keys(section, names):
    """The keys ``names`` (space-separated) of a config section, as a rule passes them."""
    return {name: section[name] for name in names.split()}


@pytest.fixture
def project(tmp_path):
    """Field, bases (base 1 on the east-west road, base 2 on the north-south one) and a fleet
    table: base 1 has 3 reconnaissance drones, base 2 one drone serving two roles (0.5,
    rounded up to 1)."""
    field = small_field(31)
    write_field(field, tmp_path / "field.tif")
    pd.DataFrame({"base": [1, 2], "row": [15, 25], "col": [16, 5]}).to_csv(
        tmp_path / "bases.csv", index=False
    )
    pd.DataFrame(
        {
            "base": [1, 2],
            "drone": ["B", "B"],
            "count": [3, 1],
            "role": ["reconnaissance", "delivery+reconnaissance"],
        }
    ).to_csv(tmp_path / "fleet.csv", index=False)
    paths = {name: tmp_path / f"{name}.{ext}" for name, ext in (("field", "tif"),)}
    paths |= {name: tmp_path / f"{name}.csv" for name in ("bases", "fleet")}
    return field, paths


def test_run_planner_writes_the_plans_of_a_base(project, fleet, tmp_path):
    field, paths = project
    settings = PlannerSettings.from_config(PLANNER, MFD_KM, fleet, 3)
    assert settings.budget_m == pytest.approx(2250.0)
    out = tmp_path / "plans.parquet"
    table = run_planner(
        1, paths["field"], paths["bases"], paths["fleet"], settings, out, tmp_path / "p.csv"
    )
    written = pd.read_parquet(out)
    assert written.drop(columns="route").equals(table)
    assert set(table["problem"]) == {"single", "fleet"}
    fleet_rows = table[table["problem"] == "fleet"]
    # base 1's three drones of fleet.csv: up to 3 routes, and the base's solver time shared
    # 1 : 3 between its problems
    assert len(fleet_rows) <= 3 and (fleet_rows["time_limit_s"] == 45.0).all()
    assert (table["distance_m"] <= settings.budget_m + 1e-6).all()
    base_cell = 15 * field.grid.width + 16
    assert all(r[0] == base_cell and r[-1] == base_cell for r in written["route"])
    # planner.routes overrides the fleet table
    again = run_planner(
        1,
        paths["field"],
        paths["bases"],
        paths["fleet"],
        replace(settings, routes=2),
        out,
        tmp_path / "p.csv",
    )
    assert (again.loc[again["problem"] == "fleet", "time_limit_s"] == 40.0).all()


def test_run_sorties_and_run_campaign(project, fleet, tmp_path):
    field, paths = project
    # each settings object reads only the keys its rule passes (workflow/rules/campaign.smk)
    sorties = SortieSettings.from_config(
        _keys(CAMPAIGN, "hours turnaround_min method time_limit_s iteration_limit"),
        _keys(PLANNER, "routes reserve_share exact_radius_m"),
        MFD_KM,
        fleet,
        3,
    )
    assert sorties.planner.time_limit_s == CAMPAIGN["time_limit_s"]
    assert sorties.planner.progress_s == ()
    per_drone = sorties.schedule.sorties_per_drone(sorties.planner.budget_m)
    assert per_drone >= 2
    pools = []
    for base, drones in ((1, 3), (2, 1)):
        pool_path = tmp_path / f"pool_{base}.parquet"
        table, pool, facts = run_sorties(
            base, paths["field"], paths["bases"], paths["fleet"], sorties, pool_path
        )
        assert facts.sorties == drones * per_drone
        assert len(pd.read_parquet(pool_path)) == len(pool.routes) == len(table)
        pools.append(pool_path)
    settings = CampaignRunSettings.from_config(
        _keys(CAMPAIGN, "hours turnaround_min targets"),
        _keys(PLANNER, "routes reserve_share"),
        MFD_KM,
        fleet,
        MISSIONS,
    )
    assert settings.budget_m == sorties.planner.budget_m
    outputs = CampaignOutputs.in_folder(tmp_path / "campaign")
    schedule = run_campaign(
        "planner", pools, paths["field"], paths["bases"], paths["fleet"], settings, outputs
    )
    assert pd.read_csv(outputs.schedule)["sortie"].tolist() == schedule["sortie"].tolist()
    # the drones of fleet.csv fly, and no more: up to 3 at base 1, 1 at base 2 (a drone
    # stops when nothing it can fly adds coverage)
    drones = schedule.groupby("base")["drone"]
    assert 2 <= drones.max()[1] <= 3 and drones.max()[2] == 1
    assert (schedule["landing_h"] <= CAMPAIGN["hours"] + 1e-9).all()
    # a no-fly zone over the sea in a corner of the field: every plan fences it
    t = field.grid.transform
    zone = shapely.box(t.c, t.f - 200.0, t.c + 200.0, t.f)
    zones = gpd.GeoDataFrame({"name": ["closed"]}, geometry=[zone], crs=field.grid.crs)
    zones.to_file(tmp_path / "zones.gpkg", driver="GPKG")
    one = run_campaign(
        "planner",
        pools,
        paths["field"],
        paths["bases"],
        paths["fleet"],
        replace(settings, routes=1),
        CampaignOutputs.in_folder(tmp_path / "one"),
        no_fly=tmp_path / "zones.gpkg",
    )
    assert (one["drone"] == 1).all() and (one["base"] == 1).any()
    for path in sorted((tmp_path / "one" / "missions").glob("*.plan")):
        (fence,) = json.loads(path.read_text())["geoFence"]["polygons"]
        assert fence["inclusion"] is False and len(fence["polygon"]) == 4
    assert (pd.read_csv(tmp_path / "one" / "missions" / "plans.csv")["fenced_zones"] == 1).all()
    plans = sorted(outputs.missions.glob("*.plan"))
    assert len(plans) == len(schedule)
    assert json.loads(plans[0].read_text())["fileType"] == "Plan"
    plan_table = pd.read_csv(outputs.missions / "plans.csv")
    assert sorted(plan_table["plan"]) == [p.name for p in plans]
    # the plans fly the schedule's speed: the drone's, at most missions.max_speed_ms
    speed = min(settings.schedule.speed_kmh / 3.6, MISSIONS["max_speed_ms"])
    for path in plans:
        items = json.loads(path.read_text())["mission"]["items"]
        assert [i["params"][1] for i in items if i["command"] == 178] == [speed]
    # a plan over missions.max_items is an error naming it, and nothing is written
    with pytest.raises(ConfigError, match=r"plan base_\d_drone_\d_sortie_\d\d has \d+ mission"):
        run_campaign(
            "planner",
            pools,
            paths["field"],
            paths["bases"],
            paths["fleet"],
            replace(settings, missions=MissionSettings(max_items=4)),
            CampaignOutputs.in_folder(tmp_path / "tiny"),
        )
    assert not (tmp_path / "tiny" / "schedule.csv").exists()
    # the curve's "all" scope ends at the share of the road importance within reach filmed
    curve = pd.read_csv(outputs.curve)
    sorties_table = pd.read_parquet(outputs.sorties)
    filmed = np.unique(
        np.concatenate([route_cells(r, field.grid.width) for r in sorties_table["route"]])
    )
    last = curve[curve["scope"] == "island"].iloc[-1]
    island = (field.importance.ravel() > 0) & (field.land.ravel() == 1)
    assert last["filmed"] == pytest.approx(
        float(field.importance.ravel()[filmed][island[filmed]].sum())
    )


def test_run_campaign_in_daily_windows_and_again_on_day_two(project, fleet, tmp_path):
    """A campaign flying from 06:00 to 07:00 local only, at drone B's speed capped at
    20 m/s; then day two from the first day's sorties.geojson."""
    _, paths = project
    campaign = {
        **CAMPAIGN,
        "start": "2017-09-21T06:00",
        "timezone": "America/Puerto_Rico",
        "windows": [["06:00", "07:00"]],
    }
    missions = {
        "height_m": 50,
        "max_speed_ms": 20,
        "min_clearance_m": 30,
        "altitude_tolerance_m": 15,
        "max_items": 500,
    }
    keys = "hours turnaround_min method time_limit_s iteration_limit start timezone windows"
    sorties = SortieSettings.from_config(
        _keys(campaign, keys),
        _keys(PLANNER, "routes reserve_share exact_radius_m"),
        MFD_KM,
        fleet,
        3,
        missions={"max_speed_ms": 20},
    )
    assert sorties.schedule.windows == ((0.0, 1.0),)
    pool_path = tmp_path / "pool_1.parquet"
    run_sorties(1, paths["field"], paths["bases"], paths["fleet"], sorties, pool_path)
    settings = CampaignRunSettings.from_config(
        _keys(campaign, "hours turnaround_min targets start timezone windows"),
        _keys(PLANNER, "routes reserve_share"),
        MFD_KM,
        fleet,
        missions,
    )
    assert settings.schedule.speed_kmh == pytest.approx(72.0)
    day_one = CampaignOutputs.in_folder(tmp_path / "one")
    schedule = run_campaign(
        "planner", [pool_path], paths["field"], paths["bases"], paths["fleet"], settings, day_one
    )
    assert len(schedule) > 0
    assert (schedule["takeoff_h"] >= 0).all() and (schedule["landing_h"] <= 1.0 + 1e-9).all()
    assert (schedule["landing_h"] - schedule["takeoff_h"]).to_numpy() == pytest.approx(
        schedule["flight_km"].to_numpy() / 72.0
    )
    written = pd.read_csv(day_one.schedule)
    assert written["takeoff_local"].str.match(r"2017-09-21T06:\d\d:\d\d-04:00").all()
    windows = pd.read_csv(day_one.windows)
    assert windows.to_dict("records") == [
        {
            "start_h": 0.0,
            "end_h": 1.0,
            "start_local": "2017-09-21T06:00:00-04:00",
            "end_local": "2017-09-21T07:00:00-04:00",
        }
    ]
    # day two: the first day's sorties are filmed before; new coverage counts only the rest
    day_two = CampaignOutputs.in_folder(tmp_path / "two")
    again = run_campaign(
        "planner",
        [pool_path],
        paths["field"],
        paths["bases"],
        paths["fleet"],
        settings,
        day_two,
        filmed=[day_one.geojson],
    )
    first = pd.read_csv(day_one.curve)
    second = pd.read_csv(day_two.curve)
    island_one = first[first["scope"] == "island"]
    island_two = second[second["scope"] == "island"]
    assert island_two["share"].iloc[0] == pytest.approx(island_one["share"].iloc[-1])
    assert island_two["share"].iloc[0] > 0
    assert again["new_coverage"].sum() < schedule["new_coverage"].sum()


def test_a_campaign_sortie_fits_the_flight_time_at_the_plans_speed(fleet):
    # Drone B: 79 km/h for 40 min, MFD 52.67 km. Flown at the capped 20 m/s its battery lasts
    # 20 * 40 * 60 = 48 000 m; uncapped (a cap above 21.9 m/s) the MFD; the reserve applies
    # to either. The planner's own routes (section 9) keep the MFD budget.
    campaign = _keys(CAMPAIGN, "hours turnaround_min method time_limit_s iteration_limit targets")
    for cap, reserve, budget in ((20, 0.0, 48_000.0), (30, 0.0, 52_666.67), (20, 0.1, 43_200.0)):
        planner = {**_keys(PLANNER, "routes exact_radius_m"), "reserve_share": reserve}
        missions = {**MISSIONS, "max_speed_ms": cap}
        sorties = SortieSettings.from_config(campaign, planner, None, fleet, 3, missions)
        run = CampaignRunSettings.from_config(campaign, planner, None, fleet, missions)
        assert sorties.planner.budget_m == pytest.approx(budget, abs=0.01)
        assert run.budget_m == pytest.approx(budget, abs=0.01)
        longest = run.schedule.sortie_hours(run.budget_m) * 60  # minutes in the air
        assert longest <= 40.0 * (1 - reserve) + 1e-9
        own = PlannerSettings.from_config({**PLANNER, "reserve_share": reserve}, None, fleet, 3)
        assert own.budget_m == pytest.approx(52_666.67 * (1 - reserve), abs=0.01)


def test_run_planner_and_run_sorties_read_the_distances_of_run_distances(project, fleet, tmp_path):
    field, paths = project
    settings = PlannerSettings.from_config(PLANNER, MFD_KM, fleet, 3)
    distances = tmp_path / "distances" / "1.npz"
    run_distances(
        1, paths["field"], paths["bases"], settings.budget_m, settings.exact_radius_m, distances
    )
    inputs = (1, paths["field"], paths["bases"], paths["fleet"], settings)
    direct = run_planner(*inputs, tmp_path / "a.parquet", tmp_path / "a.csv")
    shared = run_planner(
        *inputs, tmp_path / "b.parquet", tmp_path / "b.csv", distances_path=distances
    )
    same = ["problem", "vehicle", "distance_m", "coverage", "set_coverage", "claimed", "bound"]
    pd.testing.assert_frame_equal(direct[same], shared[same])
    a, b = pd.read_parquet(tmp_path / "a.parquet"), pd.read_parquet(tmp_path / "b.parquet")
    assert [list(r) for r in a["route"]] == [list(r) for r in b["route"]]
    assert (shared["distances_s"] > 0).all() and (shared["start_s"] > 0).all()
    sorties = SortieSettings.from_config(
        _keys(CAMPAIGN, "hours turnaround_min method time_limit_s iteration_limit"),
        _keys(PLANNER, "routes reserve_share exact_radius_m"),
        MFD_KM,
        fleet,
        3,
        missions={"max_speed_ms": 0.8},
    )
    budget = sorties.planner.budget_m
    assert budget < settings.budget_m  # flown slower: a subset of the clients
    table, pool, _ = run_sorties(
        1,
        paths["field"],
        paths["bases"],
        paths["fleet"],
        sorties,
        tmp_path / "pool.parquet",
        distances_path=distances,
    )
    assert len(pool.routes) > 0 and (table["distance_m"] <= budget + 1e-6).all()
    base_cell = 15 * field.grid.width + 16
    assert all(r[0] == base_cell and r[-1] == base_cell for r in pool.routes)
    with pytest.raises(InputDataError, match="not of base 2"):
        run_sorties(
            2,
            paths["field"],
            paths["bases"],
            paths["fleet"],
            sorties,
            tmp_path / "p2.parquet",
            distances_path=distances,
        )
    with pytest.raises(InputDataError, match="not of base 2"):
        run_planner(
            2, *inputs[1:], tmp_path / "c.parquet", tmp_path / "c.csv", distances_path=distances
        )
