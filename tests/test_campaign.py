"""The reconnaissance campaign (docs/model.md section 10): the scheduler's invariants on random
pools, toy fields whose best campaign is known, both sources on the same toy, the outputs.

Every schedule here is checked against what is recomputed in this file from the pools with
Python sets: no drone flies two sorties at once, each take-off is at least the turnaround after
the drone's landing before, every sortie lands within the horizon and takes the candidate of
its base that adds the most of what no earlier sortie filmed.
"""

from __future__ import annotations

import datetime as dt
import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dronego.campaign.daylight import Clock, flying_windows, parse_start, resolve_timezone
from dronego.campaign.exports import campaign_records, schedule_table, share_at
from dronego.campaign.filmed import filmed_before, filmed_paths
from dronego.campaign.inputs import SortieSettings
from dronego.campaign.pools import planner_pool, read_pool, walk_pool
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.run import run_sorties
from dronego.campaign.schedule import (
    CampaignSettings,
    Pool,
    coverage_curve,
    hours_to,
    pool_shares,
    schedule_campaign,
)
from dronego.campaign.summary import campaign_summary
from dronego.data.field import write_field
from dronego.errors import ConfigError, InputDataError
from dronego.export.flight import MissionSettings, flight_track
from dronego.export.missions import PlanBuilder
from dronego.files import write_geojson, write_json
from dronego.planner.plan import PlannerSettings, prepare
from dronego.plots.campaign import clock_ticks, night_spans, plot_coverage_curve
from dronego.report.campaign import campaign_sentence, campaign_table
from dronego.walk.engine import simulate

from helpers import check_plan, square_loop, toy_field
from helpers import settings as walk_settings
from validators import check_route

SPEED = 79.0  # km/h, drone B


def filmed_by(route, width):
    """The cells a route films: its own and the middle cell of each two-cell move."""
    route = np.asarray(route)
    rows, cols = np.divmod(route, width)
    jump = (np.abs(np.diff(rows)) == 2) | (np.abs(np.diff(cols)) == 2)
    return set(route.tolist()) | set(((route[:-1] + route[1:]) // 2)[jump].tolist())


def check_schedule(schedule, routes, pools, drones, importance, settings_, width):
    """The invariants of a schedule, recomputed from the pools with Python sets; a route films
    its cells and the middle cell of every two-cell move (``width``: the field's)."""
    turnaround_h = settings_.turnaround_min / 60.0
    assert schedule["takeoff_h"].is_monotonic_increasing, "sorties are planned in time order"
    assert (schedule["landing_h"] <= settings_.hours + 1e-9).all()
    flight = schedule["length_km"] / settings_.speed_kmh
    assert np.allclose(schedule["landing_h"] - schedule["takeoff_h"], flight)
    for (base, drone), own in schedule.groupby(["base", "drone"]):
        assert 1 <= drone <= drones[base]
        own = own.sort_values("takeoff_h")
        assert own["sortie"].tolist() == list(range(1, len(own) + 1))
        assert own["takeoff_h"].iloc[0] == 0.0, "every drone takes off at the start"
        gaps = own["takeoff_h"].to_numpy()[1:] - own["landing_h"].to_numpy()[:-1]
        assert (gaps >= turnaround_h - 1e-9).all(), "a take-off before the turnaround ended"
        assert np.allclose(gaps, turnaround_h), "drones fly back to back"

    def cells(route):
        return filmed_by(route, width)

    filmed: set[int] = set()
    used = {b: set() for b in pools}
    for row, route in zip(schedule.itertuples(), routes, strict=True):
        pool = pools[row.base]
        index = int(np.flatnonzero(pool.ids == row.candidate)[0])
        assert np.array_equal(pool.routes[index], route)
        assert math.isclose(row.length_km * 1000, pool.length_m[index])
        new = cells(route) - filmed
        assert row.new_coverage == pytest.approx(sum(importance[c] for c in new))
        assert row.new_coverage > 0
        left = settings_.hours - row.takeoff_h
        for j, other in enumerate(pool.routes):
            if j in used[row.base] or j == index or pool.length_m[j] > left * SPEED * 1000:
                continue
            gain = sum(importance[c] for c in cells(other) - filmed)
            assert gain <= row.new_coverage + 1e-9, "a candidate that adds more was left"
        used[row.base].add(index)
        filmed |= cells(route)
    return filmed


@st.composite
def pools_and_drones(draw):
    n_cells = draw(st.integers(20, 60))
    importance = np.array(
        draw(st.lists(st.sampled_from([0.0, 1.0, 1.5, 2.0]), min_size=n_cells, max_size=n_cells))
    )
    pools, drones = {}, {}
    for base in range(1, draw(st.integers(1, 3)) + 1):
        n = draw(st.integers(0, 8))
        routes = [
            np.array(draw(st.lists(st.integers(0, n_cells - 1), min_size=2, max_size=12)))
            for _ in range(n)
        ]
        lengths = [draw(st.floats(5_000, 50_000)) for _ in range(n)]
        pools[base] = Pool(routes, np.array(lengths), np.arange(100, 100 + n))
        drones[base] = draw(st.integers(1, 3))
    hours = draw(st.floats(0.5, 4.0))
    turnaround = draw(st.sampled_from([0.0, 10.0, 30.0]))
    return importance, pools, drones, CampaignSettings(hours, turnaround, SPEED)


@given(pools_and_drones())
@settings(max_examples=60, deadline=None)
def test_the_schedule_keeps_its_invariants_on_random_pools(case):
    importance, pools, drones, settings_ = case
    schedule, routes = schedule_campaign(pools, drones, importance, 10**6, settings_)
    filmed = check_schedule(schedule, routes, pools, drones, importance, settings_, 10**6)
    # A drone stays on the ground only when nothing that fits adds anything.
    for base, pool in pools.items():
        for drone in range(1, drones[base] + 1):
            own = schedule[(schedule["base"] == base) & (schedule["drone"] == drone)]
            free = own["landing_h"].max() + settings_.turnaround_min / 60 if len(own) else 0.0
            left_km = (settings_.hours - free) * SPEED
            for j, route in enumerate(pool.routes):
                if pool.length_m[j] <= left_km * 1000 and pool.ids[j] not in set(
                    schedule.loc[schedule["base"] == base, "candidate"]
                ):
                    assert sum(importance[c] for c in filmed_by(route, 10**6) - filmed) == 0


def test_ties_and_drone_order_are_deterministic():
    importance = np.ones(10)
    pool = Pool(
        [np.array([0, 1, 2]), np.array([3, 4, 5]), np.array([6, 7, 8])], [1e4] * 3, [7, 8, 9]
    )
    settings_ = CampaignSettings(hours=1.0, turnaround_min=30.0, speed_kmh=SPEED)
    schedule, _ = schedule_campaign({2: pool, 1: pool}, {1: 2, 2: 1}, importance, 100, settings_)
    # Base 1's drones first (1, then 2), then base 2's; equal gains: the first in pool order.
    assert schedule[["base", "drone", "candidate"]].values.tolist()[:3] == [
        [1, 1, 7],
        [1, 2, 8],
        [2, 1, 9],
    ]
    again, _ = schedule_campaign({1: pool, 2: pool}, {2: 1, 1: 2}, importance, 100, settings_)
    pd.testing.assert_frame_equal(schedule, again)


def test_a_sortie_that_would_land_after_the_horizon_is_not_flown():
    importance = np.ones(10)
    long, short = np.array([0, 1, 2, 3, 4, 5]), np.array([6, 7])
    pool = Pool([long, short], [SPEED * 1000 * 0.9, SPEED * 1000 * 0.2], [1, 2])
    settings_ = CampaignSettings(hours=1.0, turnaround_min=6.0, speed_kmh=SPEED)
    schedule, _ = schedule_campaign({1: pool}, {1: 1}, importance, 100, settings_)
    # The long one first (0 to 0.9 h); the short one would land at 1.2 h: not flown.
    assert schedule["candidate"].tolist() == [1]
    settings_ = CampaignSettings(hours=1.3, turnaround_min=6.0, speed_kmh=SPEED)
    schedule, _ = schedule_campaign({1: pool}, {1: 1}, importance, 100, settings_)
    assert schedule["candidate"].tolist() == [1, 2]
    assert schedule["takeoff_h"].tolist() == pytest.approx([0.0, 1.0])


def test_sorties_per_drone_fit_the_horizon():
    settings_ = CampaignSettings(hours=24.0, turnaround_min=30.0, speed_kmh=SPEED)
    flight = 52_667 / 1000 / SPEED  # 0.667 h
    n = settings_.sorties_per_drone(52_667)
    assert (n - 1) * (flight + 0.5) + flight <= 24.0 < n * (flight + 0.5) + flight
    assert CampaignSettings(0.5, 30.0, SPEED).sorties_per_drone(52_667) == 0
    with pytest.raises(ConfigError, match=r"campaign\.turnaround_min"):
        schedule_campaign({}, {}, np.ones(3), 3, CampaignSettings(24.0, -1.0, SPEED))
    with pytest.raises(ConfigError, match=r"campaign\.hours"):
        CampaignSettings(0.0, 30.0, SPEED).validate()


def test_the_curve_counts_a_cell_once_from_the_landing_that_filmed_it():
    importance = np.array([1.0, 1.0, 2.0, 0.0, 4.0])
    schedule = pd.DataFrame({"landing_h": [2.0, 1.0, 3.0]})
    routes = [np.array([0, 1]), np.array([1, 2]), np.array([2, 3, 4])]
    curve = coverage_curve(schedule, routes, importance, 100, {"all": np.arange(5)})
    # landings at 1 h (cells 1, 2: 3 of 8), 2 h (+ cell 0: 4), 3 h (+ cell 4: 8)
    assert curve["hours"].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert curve["share"].tolist() == pytest.approx([0.0, 3 / 8, 4 / 8, 1.0])
    assert hours_to(curve, "all", 0.5) == 2.0 and math.isnan(hours_to(curve, "all", 1.01))
    assert share_at(curve, "all", [0.5, 1.0, 2.5, 9.0]).tolist() == pytest.approx(
        [0.0, 3 / 8, 4 / 8, 1.0]
    )


# ---------------------------------------------------------------------------- toy campaigns

#: Two separate road loops, west (weight 2) and east (weight 1), and a base between them; a
#: sortie of BUDGET metres films one loop (with the way there and back), never both.
WEST, EAST = square_loop(8, 1, 6, 2.0), square_loop(8, 23, 6, 1.0)
BASE = (10, 14)
BUDGET = 4200.0


def two_loops():
    return toy_field(30, {**WEST, **EAST})


def two_sorties(turnaround_min=30.0):
    """A horizon in which one drone flies exactly two sorties of BUDGET metres."""
    flight = BUDGET / 1000 / SPEED
    return CampaignSettings(2 * flight + turnaround_min / 60 + 1e-6, turnaround_min, SPEED)


def planner_settings(**kw):
    return PlannerSettings(
        budget_m=BUDGET, time_limit_s=30, iteration_limit=300, seed=3, progress_s=(), **kw
    )


def loop_cells(field, loop):
    return {r * field.grid.width + c for r, c in loop}


def check_sorties(field, schedule, routes, budget):
    origin = BASE[0] * field.grid.width + BASE[1]
    for row, route in zip(schedule.itertuples(), routes, strict=True):
        length = check_route(route, origin, field.land, field.elevation, 100.0, budget, 8)
        assert length == pytest.approx(row.length_km * 1000)


@pytest.mark.parametrize("method", ["joint", "sequential"])
def test_two_loops_each_one_sortie_are_filmed_whole_in_two_sorties(method):
    field = two_loops()
    settings_ = two_sorties()
    planner = planner_settings()
    prepared = prepare(field, BASE, planner)
    sorties = settings_.sorties_per_drone(BUDGET)
    assert sorties == 2
    pool, facts = planner_pool(prepared, sorties, planner, field.land.size, method)
    assert facts.method == method and facts.routes == len(pool.routes) <= 2
    importance = field.importance.ravel().astype(float)
    schedule, routes = schedule_campaign({1: pool}, {1: 1}, importance, 30, settings_)
    check_sorties(field, schedule, routes, BUDGET)
    check_schedule(schedule, routes, {1: pool}, {1: 1}, importance, settings_, width=30)
    scopes = campaign_scopes(field, {1: BASE}, BUDGET)
    assert set(scopes["all"].tolist()) == loop_cells(field, WEST) | loop_cells(field, EAST)
    curve = coverage_curve(schedule, routes, importance, 30, scopes)
    # The best campaign: the heavier west loop first (2/3 of the importance), then the east.
    assert len(schedule) == 2
    assert loop_cells(field, WEST) <= set(routes[0].tolist())
    assert loop_cells(field, EAST) <= set(routes[1].tolist())
    points = curve[curve["scope"] == "all"]
    assert points["share"].tolist() == pytest.approx([0.0, 2 / 3, 1.0])
    assert hours_to(curve, "all", 0.95) == pytest.approx(schedule["landing_h"].iloc[1])


def test_the_walk_and_the_planner_on_the_same_toy():
    field = two_loops()
    result = simulate(field, BASE, walk_settings(mfd_m=BUDGET), np.arange(400), seed=5)
    walks = result.table.assign(route=[result.route(i) for i in range(len(result.table))])
    walks_pool = walk_pool(walks, BUDGET)
    assert len(walks_pool.routes) > 0
    assert (walks_pool.length_m <= BUDGET).all()
    planner = planner_settings()
    planned, _ = planner_pool(prepare(field, BASE, planner), 4, planner, field.land.size)
    importance = field.importance.ravel().astype(float)
    settings_ = CampaignSettings(hours=6.0, turnaround_min=30.0, speed_kmh=SPEED)
    scopes = campaign_scopes(field, {1: BASE}, BUDGET)
    shares = {}
    for source, pool in (("walk", walks_pool), ("planner", planned)):
        schedule, routes = schedule_campaign({1: pool}, {1: 2}, importance, 30, settings_)
        check_sorties(field, schedule, routes, BUDGET)
        check_schedule(schedule, routes, {1: pool}, {1: 2}, importance, settings_, width=30)
        curve = coverage_curve(schedule, routes, importance, 30, scopes)
        shares[source] = curve.loc[curve["scope"] == "all", "share"].max()
        # With time to spare, the campaign films all its candidates film, and no more.
        ceiling = pool_shares({1: pool}, importance, 30, scopes)["all"]
        assert shares[source] == pytest.approx(ceiling)
    assert shares["planner"] == pytest.approx(1.0)
    assert shares["walk"] < shares["planner"]


def test_the_outputs_of_a_toy_campaign(tmp_path):
    field = two_loops()
    planner = planner_settings()
    pool, _ = planner_pool(prepare(field, BASE, planner), 2, planner, field.land.size)
    importance = field.importance.ravel().astype(float)
    settings_ = two_sorties()
    schedule, routes = schedule_campaign({1: pool}, {1: 1}, importance, 30, settings_)
    scopes = campaign_scopes(field, {1: BASE}, BUDGET)
    curve = coverage_curve(schedule, routes, importance, 30, scopes).assign(source="planner")
    curve["pool_share"] = curve["scope"].map(pool_shares({1: pool}, importance, 30, scopes))
    pools = pd.DataFrame(
        {"base": [1], "method": ["joint"], "time_limit_s": [30.0], "iteration_limit": [300]}
    )
    table = schedule_table(schedule, curve, "planner", "B", pools)
    assert table["cum_share_reach"].tolist() == pytest.approx([2 / 3, 1.0])
    assert table["cum_share_island"].tolist() == pytest.approx(
        [2 * len(WEST) / (2 * len(WEST) + len(EAST)), 1.0]
    )
    assert table["plan"].tolist() == [
        "base_1_drone_1_sortie_01.plan",
        "base_1_drone_1_sortie_02.plan",
    ]
    assert (table["time_limit_s"] == 30.0).all() and (table["method"] == "joint").all()
    missions = MissionSettings()
    speed_ms = missions.speed_ms(SPEED)
    plans, records, placemarks, facts = campaign_records(
        PlanBuilder(field, missions), table, routes, speed_ms
    )
    assert list(plans) == table["plan"].tolist() == facts["plan"].tolist()
    assert len(placemarks) == 2 and speed_ms == 20.0
    for name, route in zip(table["plan"], routes, strict=True):
        check_plan(plans[name], field, route, 50.0, speed_ms=speed_ms)
    assert records.crs.to_epsg() == 4326
    waypoints = [len(plans[name]["mission"]["items"]) - 2 for name in table["plan"]]
    assert [len(g.coords) for g in records.geometry] == waypoints == facts["waypoints"].tolist()
    summary = campaign_summary(table, curve, [0.5, 0.8, 0.95], settings_.hours)
    row = summary[summary["scope"] == "all"].iloc[0]
    assert row["share"] == pytest.approx(1.0) and row["sorties"] == 2
    assert row["hours_to_50"] == pytest.approx(table["landing_h"].iloc[0])
    assert row["hours_to_95"] == pytest.approx(table["landing_h"].iloc[1])


def summary_of(planner_share, walk_share, planner_hours, walk_hours):
    rows = []
    for source, share, hours in (
        ("planner", planner_share, planner_hours),
        ("walk", walk_share, walk_hours),
    ):
        rows.append(
            {
                "source": source,
                "scope": "all",
                "importance": 100.0,
                "sorties": 10,
                "flown_km": 500.0,
                "hours": 24.0,
                "share": share,
                "pool_share": share,
                "hours_to_50": hours[0],
                "hours_to_80": hours[1],
                "hours_to_95": hours[2],
            }
        )
    return pd.DataFrame(rows)


def test_the_report_says_what_was_reached_and_what_not():
    nan = float("nan")
    summary = summary_of(0.931, 0.033, (6.0, 14.5, nan), (nan, nan, nan))
    text = campaign_sentence(summary, [0.5, 0.8, 0.95])
    assert "50 % in 6.0 h and 80 % in 14.5 h" in text
    assert "95 % is not reached in 24 h, which ends with 93.1 % filmed" in text
    assert "none of the targets; 50 %, 80 % and 95 % are not reached in 24 h" in text
    assert "3.3 %" in text and "28.2 times the share" in text
    table = campaign_table(summary, [0.5, 0.8, 0.95])
    assert table.loc[0, "planner: 95 %"] == "not reached in 24 h"
    assert table.loc[0, "planner: 50 %"] == "6.0 h"
    both = campaign_sentence(
        summary_of(1.0, 0.96, (2.0, 4.0, 8.0), (5.0, 12.0, 20.0)), [0.5, 0.8, 0.95]
    )
    assert "To 50 % it is 2.5 times faster (2.0 h against 5.0 h)." in both
    assert "To 95 % it is 2.5 times faster (8.0 h against 20.0 h)." in both


def test_the_interactive_map_shows_each_campaign_coloured_by_take_off_time():
    """Menu entries "campaign: <source>" after the experiments; one line per sortie of the first
    24 h, coloured on viridis by take-off hour, with a colour bar; later sorties left out."""
    import geopandas as gpd
    from matplotlib import colormaps
    from matplotlib.colors import to_hex
    from shapely.geometry import LineString

    from dronego import report

    from helpers import map_bases_and_destinations

    field = two_loops()
    bases, destinations = map_bases_and_destinations()
    line = LineString([(-66.0, 18.4), (-66.01, 18.41), (-66.0, 18.4)])
    sorties = gpd.GeoDataFrame(
        {
            "base": [1, 1, 1],
            "drone": [1, 2, 1],
            "sortie": [1, 1, 2],
            "takeoff_h": [0.0, 12.0, 30.0],
            "landing_h": [0.7, 12.7, 30.7],
            "length_km": [50.0, 50.0, 50.0],
            "new_coverage": [9.0, 3.0, 1.0],
        },
        geometry=[line, line, line],
        crs="EPSG:4326",
    )
    chosen = gpd.GeoDataFrame(
        {"base": [1], "role": ["fleet"], "walker": [4], "coverage": [9.0], "order": [1.0]},
        geometry=[line],
        crs="EPSG:4326",
    )
    fig = report.interactive_map(
        field, bases, destinations, {"modified": chosen}, campaigns={"planner": sorties}
    )
    labels = [b.label for b in fig.layout.updatemenus[0].buttons]
    assert labels == ["modified", "campaign: planner"]
    lines = [t for t in fig.data if t.name == "base 1: planner sorties"]
    assert len(lines) == 2, "the sortie that takes off after 24 h is left out"
    viridis = colormaps["viridis"]
    assert [t.line.color for t in lines] == [to_hex(viridis(0.0)), to_hex(viridis(0.5))]
    assert [t.showlegend for t in lines] == [True, False]
    bar = [t for t in fig.data if t.name == "planner take-off times"]
    assert len(bar) == 1 and bar[0].marker.showscale and bar[0].marker.cmax == 24.0
    visible = fig.layout.updatemenus[0].buttons[1].args[0]["visible"]
    shown = [t.name for t, v in zip(fig.data, visible, strict=True) if v is True]
    assert shown == [
        *(["base 1: planner sorties"] * 2),
        "planner take-off times",
        "destinations",
        "bases",
    ]
    assert [t.visible for t in fig.data][:1] == [True]  # the first experiment is shown first
    with pytest.raises(ValueError, match="campaign: planner"):
        report.interactive_map(
            field,
            bases,
            destinations,
            {"campaign: planner": chosen},
            campaigns={"planner": sorties},
        )


# ---------------------------------------------------------------------------- flying windows

#: The San Juan test region (config/test.yaml) and its local zone (AST, UTC-4, no DST).
SAN_JUAN_BBOX = (-66.18, 18.30, -65.98, 18.50)
AST = dt.timezone(dt.timedelta(hours=-4))


def clock_at(start="2017-09-21T06:00", zone="America/Puerto_Rico"):
    return Clock(parse_start(start, resolve_timezone(zone, SAN_JUAN_BBOX)))


def noaa_civil_twilight(day, lon, lat):
    """Civil dawn and dusk (UTC datetimes: the sun's centre 6 degrees below the horizon) by
    NOAA's general solar position formulas (fractional year, equation of time, declination;
    about a minute's accuracy), independent of astral."""
    doy = day.timetuple().tm_yday
    gamma = 2 * math.pi / 365 * (doy - 1)
    eqtime = 229.18 * (
        0.000075
        + 0.001868 * math.cos(gamma)
        - 0.032077 * math.sin(gamma)
        - 0.014615 * math.cos(2 * gamma)
        - 0.040849 * math.sin(2 * gamma)
    )
    decl = (
        0.006918
        - 0.399912 * math.cos(gamma)
        + 0.070257 * math.sin(gamma)
        - 0.006758 * math.cos(2 * gamma)
        + 0.000907 * math.sin(2 * gamma)
        - 0.002697 * math.cos(3 * gamma)
        + 0.00148 * math.sin(3 * gamma)
    )
    phi = math.radians(lat)
    ha = math.degrees(
        math.acos(
            math.cos(math.radians(96.0)) / (math.cos(phi) * math.cos(decl))
            - math.tan(phi) * math.tan(decl)
        )
    )
    midnight = dt.datetime.combine(day, dt.time(0), tzinfo=dt.UTC)
    dawn = midnight + dt.timedelta(minutes=720 - 4 * (lon + ha) - eqtime)
    dusk = midnight + dt.timedelta(minutes=720 - 4 * (lon - ha) - eqtime)
    return dawn, dusk


def test_daylight_windows_are_civil_dawn_to_dusk_at_the_region_centre():
    clock = clock_at("2017-09-21T00:00", "auto")
    assert str(clock.start.tzinfo) == "America/Puerto_Rico"
    windows = flying_windows(clock, 72.0, "daylight", SAN_JUAN_BBOX)
    assert len(windows) == 3
    lon, lat = -66.08, 18.40
    for i, (begin, end) in enumerate(windows):
        day = dt.date(2017, 9, 21 + i)
        dawn, dusk = noaa_civil_twilight(day, lon, lat)
        assert abs(clock.at(begin) - dawn) < dt.timedelta(minutes=2)
        assert abs(clock.at(end) - dusk) < dt.timedelta(minutes=2)
    # the published civil twilight of San Juan on 2017-09-21: about 05:52 to 18:44 AST
    first = [clock.at(h).astimezone(AST) for h in windows[0]]
    published = [
        dt.datetime(2017, 9, 21, 5, 52, tzinfo=AST),
        dt.datetime(2017, 9, 21, 18, 44, tzinfo=AST),
    ]
    for got, expected in zip(first, published, strict=True):
        assert abs(got - expected) < dt.timedelta(minutes=3)
    assert clock.iso(windows[0][0]).startswith("2017-09-21T05:5")
    assert clock.iso(windows[0][0]).endswith("-04:00")
    # from the default start (06:00, after dawn) the first window opens at once
    from_six = flying_windows(clock_at(), 24.0, "daylight", SAN_JUAN_BBOX)
    assert from_six[0][0] == 0.0 and from_six[0][1] == pytest.approx(windows[0][1] - 6.0)
    assert from_six[1][1] == 24.0  # the next day's window, cut at the horizon


def test_daily_windows_repeat_every_local_day_within_the_horizon():
    windows = flying_windows(clock_at(), 50.0, [["13:00", "17:00"], ["07:00", "11:30"]])
    # from 06:00 on day 1: 07:00-11:30, 13:00-17:00, then the same on days 2 and 3 (cut at
    # 08:00 on day 3, 50 h after the start)
    assert np.allclose(windows, [(1.0, 5.5), (7.0, 11.0), (25.0, 29.5), (31.0, 35.0), (49.0, 50.0)])
    assert flying_windows(clock_at(), 30.0, None) == ((0.0, 30.0),)
    with pytest.raises(ConfigError, match=r"campaign\.windows\[0\]"):
        flying_windows(clock_at(), 24.0, [["18:00", "06:00"]])
    with pytest.raises(ConfigError, match=r"campaign\.windows"):
        flying_windows(clock_at(), 24.0, [["7 am", "11:00"]])
    with pytest.raises(ConfigError, match=r"campaign\.timezone"):
        resolve_timezone("Mars/Olympus_Mons", SAN_JUAN_BBOX)
    with pytest.raises(ConfigError, match=r"campaign\.start"):
        parse_start("21 September 2017", resolve_timezone("UTC", None))


def test_local_times_and_windows_count_real_hours_across_a_change_of_offset():
    # New York leaves daylight saving time at 02:00 on 2017-11-05: that day has 25 hours
    clock = Clock(parse_start("2017-11-04T12:00", resolve_timezone("America/New_York", None)))
    assert clock.iso(24.0) == "2017-11-05T11:00:00-05:00"
    windows = flying_windows(clock, 48.0, [["07:00", "08:00"]])
    # 07:00 EST on the 5th is 20 real hours after noon EDT on the 4th (not 19), then a day on
    assert np.allclose(windows, [(20.0, 21.0), (44.0, 45.0)])


def test_settings_from_config_cap_the_speed_and_make_the_windows(fleet):
    campaign = {
        "hours": 72,
        "turnaround_min": 30,
        "start": "2017-09-21T06:00",
        "timezone": "auto",
        "windows": "daylight",
    }
    missions = {"max_speed_ms": 20}
    settings_ = CampaignSettings.from_config(campaign, fleet, missions, SAN_JUAN_BBOX)
    assert settings_.speed_kmh == pytest.approx(72.0)  # drone B's 79 km/h capped at 20 m/s
    uncapped = CampaignSettings.from_config(campaign, fleet, None, SAN_JUAN_BBOX)
    assert uncapped.speed_kmh == pytest.approx(SPEED)
    # three days and the 9 minutes from dawn on day 4 to its 06:00, the horizon
    assert len(settings_.windows) == 4 and settings_.windows[0][0] == 0.0
    assert settings_.windows[-1][1] - settings_.windows[-1][0] == pytest.approx(0.14, abs=0.02)
    assert settings_.local(0.0) == "2017-09-21T06:00:00-04:00"
    assert settings_.local(26.5) == "2017-09-22T08:30:00-04:00"
    nights = CampaignSettings.from_config(
        {**campaign, "windows": None, "timezone": "America/Puerto_Rico"}, fleet, missions
    )
    assert nights.windows is None and nights.flight_windows() == ((0.0, 72.0),)


@pytest.mark.parametrize("budget_m", [4_000.0, 30_000.0, 52_667.0])
@pytest.mark.parametrize("windows", [None, ((0.0, 5.0), (7.0, 9.3), (20.0, 24.0))])
def test_sorties_per_drone_count_the_sorties_that_fit_the_windows(budget_m, windows):
    settings_ = CampaignSettings(24.0, 30.0, SPEED, windows)
    flight, turnaround = budget_m / 1000 / SPEED, 0.5
    count, t = 0, 0.0
    for begin, end in settings_.flight_windows():  # fly back to back, minute by minute
        t = max(t, begin)
        while t + flight <= end + 1e-9:
            count += 1
            t += flight + turnaround
    assert settings_.sorties_per_drone(budget_m) == count


def test_a_drone_waits_for_the_next_window_when_nothing_fits_the_rest_of_this_one():
    importance = np.ones(10)
    pool = Pool(
        [np.array([0, 1, 2]), np.array([3, 4]), np.array([5])], [SPEED * 800.0] * 3, [1, 2, 3]
    )
    windows = ((0.6, 1.6), (2.0, 3.0), (3.1, 3.5))
    settings_ = CampaignSettings(3.5, 0.0, SPEED, windows)
    schedule, _ = schedule_campaign({1: pool}, {1: 1}, importance, 100, settings_)
    # free at 0 h, it waits for 0.6 h; free at 1.4 h, 0.8 h does not fit before 1.6 h: it
    # waits for 2.0 h; the third fits no window left (3.1 to 3.5 h is too short)
    assert schedule["candidate"].tolist() == [1, 2]
    assert schedule["takeoff_h"].tolist() == pytest.approx([0.6, 2.0])
    assert schedule["landing_h"].tolist() == pytest.approx([1.4, 2.8])


@st.composite
def windowed_pools(draw):
    importance, pools, drones, settings_ = draw(pools_and_drones())
    cuts = sorted(draw(st.lists(st.floats(0.0, 8.0), min_size=2, max_size=6, unique=True)))
    windows = tuple((a, b) for a, b in zip(cuts[::2], cuts[1::2], strict=False) if b > a)
    hours = max(cuts[-1], 0.1)
    return (
        importance,
        pools,
        drones,
        CampaignSettings(hours, settings_.turnaround_min, SPEED, windows),
    )


def window_of(windows, takeoff, landing):
    """The index of the window a sortie takes off and lands in (None: none)."""
    for i, (begin, end) in enumerate(windows):
        if begin - 1e-9 <= takeoff and landing <= end + 1e-9:
            return i
    return None


@given(windowed_pools())
@settings(max_examples=60, deadline=None)
def test_no_sortie_takes_off_or_lands_outside_a_window(case):
    importance, pools, drones, settings_ = case
    calls = []

    def flown(route):
        calls.append(id(route))
        return 1.1 * len(route) * 1000.0  # not the pool's length: the plan's

    schedule, routes = schedule_campaign(pools, drones, importance, 10**6, settings_, flown)
    windows = settings_.windows
    assert len(calls) == len(set(calls)), "a candidate's flight plan is measured once"
    for row, route in zip(schedule.itertuples(), routes, strict=True):
        assert window_of(windows, row.takeoff_h, row.landing_h) is not None
        assert row.flight_km == pytest.approx(1.1 * len(route))
        assert row.landing_h - row.takeoff_h == pytest.approx(row.flight_km / SPEED)
    filmed: set[int] = set()
    free = {}
    used = {b: set() for b in pools}
    for row, route in zip(schedule.itertuples(), routes, strict=True):
        last = free.get((row.base, row.drone), 0.0)
        assert row.takeoff_h >= last - 1e-9
        # it takes off as soon as it is free, or at the next window's start
        starts = [b for b, e in windows if b >= last - 1e-9]
        assert row.takeoff_h == pytest.approx(last) or any(
            row.takeoff_h == pytest.approx(b) for b in starts
        )
        free[row.base, row.drone] = row.landing_h + settings_.turnaround_min / 60
        new = filmed_by(route, 10**6) - filmed
        assert row.new_coverage == pytest.approx(sum(importance[c] for c in new))
        assert row.new_coverage > 0
        # no candidate of its base left that adds more lands before this window ends
        end = windows[window_of(windows, row.takeoff_h, row.landing_h)][1]
        pool = pools[row.base]
        for j, other in enumerate(pool.routes):
            if pool.ids[j] in used[row.base] or pool.ids[j] == row.candidate:
                continue
            if row.takeoff_h + 1.1 * len(other) / SPEED > end + 1e-9:
                continue
            gain = sum(importance[c] for c in filmed_by(other, 10**6) - filmed)
            assert gain <= row.new_coverage + 1e-9, "a candidate that adds more was left"
        used[row.base].add(row.candidate)
        filmed |= filmed_by(route, 10**6)


def test_airborne_time_is_the_flight_plans_length_over_its_speed():
    """The pool is planned flat, the track flown over ridges: the schedule's airborne time is
    the track's length (not the pool's) at the capped speed, for every sortie."""
    flat = two_loops()
    planner = planner_settings()
    pool, _ = planner_pool(prepare(flat, BASE, planner), 3, planner, flat.land.size)
    ridges = np.broadcast_to((np.arange(30)[None, :] % 4) * 35.0, flat.elevation.shape)
    field = replace(flat, elevation=ridges.astype(np.float32))
    mission = MissionSettings(max_speed_ms=15.0)
    speed_kmh = mission.speed_ms(SPEED) * 3.6
    assert speed_kmh == pytest.approx(54.0)
    settings_ = CampaignSettings(hours=0.7, turnaround_min=10.0, speed_kmh=speed_kmh)
    importance = field.importance.ravel().astype(float)
    calls = []

    def flown(route):
        calls.append(id(route))
        return flight_track(field, route, mission).length_m

    schedule, routes = schedule_campaign({1: pool}, {1: 1}, importance, 30, settings_, flown)
    assert len(schedule) >= 2
    assert len(calls) == len(set(calls)) <= len(pool.routes)
    for row, route in zip(schedule.itertuples(), routes, strict=True):
        track = flight_track(field, route, mission)
        assert row.flight_km * 1000 == pytest.approx(track.length_m)
        assert row.landing_h - row.takeoff_h == pytest.approx(
            track.length_m / mission.speed_ms(SPEED) / 3600
        )
        assert track.length_m > row.length_km * 1000 + 100  # the climbs and descents
        assert row.landing_h <= settings_.hours + 1e-9


def four_point_curve() -> pd.DataFrame:
    """A planner's curve of all bases reaching 50, 80 and 95 % at 2.0, 26.5 and 30.0 h."""
    return pd.DataFrame(
        {
            "source": "planner",
            "scope": "all",
            "hours": [0.0, 2.0, 26.5, 30.0],
            "filmed": [1.0, 5.0, 8.0, 9.5],
            "total": 10.0,
            "share": [0.1, 0.5, 0.8, 0.95],
            "pool_share": 1.0,
        }
    )


def test_hours_to_targets_count_from_the_start_with_local_clock_times():
    curve = four_point_curve()
    schedules = pd.DataFrame({"source": ["planner"], "base": [1], "length_km": [40.0]})
    summary = campaign_summary(schedules, curve, [0.5, 0.8, 0.95], 72.0, clock_at())
    row = summary.iloc[0]
    assert row["share_filmed_before"] == pytest.approx(0.1)
    assert [row["hours_to_50"], row["hours_to_80"], row["hours_to_95"]] == [2.0, 26.5, 30.0]
    assert row["clock_to_50"] == "2017-09-21T08:00:00-04:00"
    assert row["clock_to_80"] == "2017-09-22T08:30:00-04:00"
    assert row["clock_to_95"] == "2017-09-22T12:00:00-04:00"
    never = campaign_summary(schedules, curve, [0.99], 72.0, clock_at()).iloc[0]
    assert math.isnan(never["hours_to_99"]) and never["clock_to_99"] == ""


def test_the_curve_shades_the_nights_and_labels_local_times(tmp_path):
    nights = night_spans(pd.DataFrame({"start_h": [0.0, 23.9], "end_h": [12.7, 36.7]}), 48.0)
    assert nights == [(12.7, 23.9), (36.7, 48.0)]
    ticks, labels = clock_ticks(clock_at("2017-09-21T05:00"), 26.0)
    assert ticks[:3] == [1.0, 7.0, 13.0] and labels[:4] == ["06:00", "12:00", "18:00", "22 Sep"]
    curve = pd.DataFrame(
        {
            "source": "planner",
            "scope": "all",
            "hours": [0.0, 2.0, 30.0],
            "share": [0.1, 0.5, 0.9],
            "total": 10.0,
        }
    )
    windows = pd.DataFrame({"start_h": [0.0, 23.9], "end_h": [12.7, 36.7]})
    path = tmp_path / "curve.png"
    plot_coverage_curve(curve, path, hours=48.0, windows=windows, clock=clock_at())
    assert path.stat().st_size > 0


# ---------------------------------------------------------------------------- re-planning


def toy_campaign_files(tmp_path):
    """The toy's campaign of two sorties (west loop, then east) and its sorties.geojson and
    QGroundControl plans, as plan_campaign writes them."""
    field = two_loops()
    planner = planner_settings()
    pool, _ = planner_pool(prepare(field, BASE, planner), 2, planner, field.land.size)
    importance = field.importance.ravel().astype(float)
    schedule, routes = schedule_campaign({1: pool}, {1: 1}, importance, 30, two_sorties())
    scopes = campaign_scopes(field, {1: BASE}, BUDGET)
    curve = coverage_curve(schedule, routes, importance, 30, scopes)
    table = schedule_table(schedule, curve, "planner", "B")
    builder = PlanBuilder(field, MissionSettings(), None)
    plans, records, _, _ = campaign_records(builder, table, routes, 20.0)
    write_geojson(records, tmp_path / "sorties.geojson")
    for name, plan in plans.items():
        write_json(tmp_path / name, plan)
    return field, table, routes


def test_cells_filmed_before_from_sorties_geojson_another_crs_and_plan_files(tmp_path):
    import geopandas as gpd
    from shapely.geometry import LineString, Point

    field, table, routes = toy_campaign_files(tmp_path)
    width = field.grid.width
    flown = [set(np.asarray(r).tolist()) for r in routes]

    def neighbours(cells):
        rows, cols = np.divmod(np.array(sorted(cells)), width)
        return {
            (r + dr) * width + c + dc
            for r, c in zip(rows, cols, strict=True)
            for dr in (-1, 0, 1)
            for dc in (-1, 0, 1)
        }

    before = filmed_before(field, [tmp_path / "sorties.geojson"])
    got = set(np.flatnonzero(before).tolist())
    assert flown[0] | flown[1] <= got <= neighbours(flown[0] | flown[1])
    # one plan (the first sortie's, the west loop): its cells and no east-loop cell
    first = filmed_before(field, filmed_paths(tmp_path / table["plan"].iloc[0]))
    got = set(np.flatnonzero(first).tolist())
    assert flown[0] <= got <= neighbours(flown[0])
    assert not loop_cells(field, EAST) & got
    # a folder: its .plan files
    assert filmed_paths(tmp_path) == sorted(tmp_path.glob("*.plan")) and len(table) == 2
    both = filmed_before(field, filmed_paths(tmp_path))
    assert set(np.flatnonzero(both).tolist()) >= flown[0] | flown[1]
    # a LineString in Web Mercator, written as a GeoPackage, along row 1 (the west loop's
    # top edge) from column 1 to column 6
    t = field.grid.transform
    xy = [(t.c + (c + 0.5) * t.a, t.f + 1.5 * t.e) for c in (1, 6)]
    line = gpd.GeoSeries([LineString(xy)], crs=field.grid.crs).to_crs("EPSG:3857")
    gpd.GeoDataFrame({"name": ["edge"]}, geometry=line).to_file(tmp_path / "edge.gpkg")
    edge = filmed_before(field, [tmp_path / "edge.gpkg"])
    assert set(np.flatnonzero(edge).tolist()) == {1 * width + c for c in range(1, 7)}
    # a file of points: no line geometry; lines outside the field: not over the region
    points = gpd.GeoDataFrame(geometry=[Point(xy[0])], crs=field.grid.crs)
    points.to_file(tmp_path / "points.geojson")
    with pytest.raises(InputDataError, match=r"points\.geojson has no line geometry"):
        filmed_before(field, [tmp_path / "points.geojson"])
    far = gpd.GeoDataFrame(geometry=[LineString([(10.0, 50.0), (10.1, 50.1)])], crs="EPSG:4326")
    far.to_file(tmp_path / "far.geojson")
    with pytest.raises(InputDataError, match=r"far\.geojson do not pass over the region"):
        filmed_before(field, [tmp_path / "far.geojson"])
    (tmp_path / "bad.plan").write_text('{"fileType": "Plan"}')
    with pytest.raises(InputDataError, match=r"bad\.plan is not a QGroundControl plan"):
        filmed_before(field, [tmp_path / "bad.plan"])


def test_a_campaign_after_the_first_day_films_only_what_is_left(tmp_path):
    field, table, _ = toy_campaign_files(tmp_path)
    importance = field.importance.ravel().astype(float)
    before = filmed_before(field, filmed_paths(tmp_path / table["plan"].iloc[0]))
    planner = planner_settings()
    pool, _ = planner_pool(prepare(field, BASE, planner), 2, planner, field.land.size)
    scopes = campaign_scopes(field, {1: BASE}, BUDGET)
    settings_ = two_sorties()
    schedule, flown = schedule_campaign(
        {1: pool}, {1: 1}, importance, 30, settings_, filmed_before=before
    )
    # the west loop is filmed: the only sortie left to fly is the east loop
    assert len(schedule) == 1 and loop_cells(field, EAST) <= set(flown[0].tolist())
    assert schedule["new_coverage"].iloc[0] == pytest.approx(
        importance[sorted(loop_cells(field, EAST))].sum()
    )
    curve = coverage_curve(schedule, flown, importance, 30, scopes, before)
    points = curve[curve["scope"] == "all"]
    assert points["share"].tolist() == pytest.approx([2 / 3, 1.0])
    assert pool_shares({1: pool}, importance, 30, scopes, before)["all"] == pytest.approx(1.0)


def test_day_two_pool_is_planned_on_the_roads_not_filmed(tmp_path, fleet):
    field, table, _ = toy_campaign_files(tmp_path)
    write_field(field, tmp_path / "field.tif")
    pd.DataFrame({"base": [1], "row": [BASE[0]], "col": [BASE[1]]}).to_csv(
        tmp_path / "bases.csv", index=False
    )
    pd.DataFrame({"base": [1], "drone": ["B"], "count": [1], "role": ["reconnaissance"]}).to_csv(
        tmp_path / "fleet.csv", index=False
    )
    settings_ = SortieSettings(schedule=two_sorties(), planner=planner_settings(), method="joint")
    paths = (tmp_path / "field.tif", tmp_path / "bases.csv", tmp_path / "fleet.csv")
    west = loop_cells(field, WEST)
    _, day_one, _ = run_sorties(1, *paths, settings_, tmp_path / "one.parquet")
    assert any(west <= set(r.tolist()) for r in day_one.routes)
    filmed = filmed_paths(tmp_path / table["plan"].iloc[0])  # the west loop, flown
    _, day_two, _ = run_sorties(1, *paths, settings_, tmp_path / "two.parquet", filmed)
    assert day_two.routes and not any(west & set(r.tolist()) for r in day_two.routes)
    assert any(loop_cells(field, EAST) <= set(r.tolist()) for r in day_two.routes)


def test_flown_lines_mark_every_cell_they_cross_exactly():
    from shapely.geometry import LineString, box

    from dronego.campaign.filmed import segment_cells

    # through the corner (2, 1): the two cells it only touches there are not crossed
    rows, cols = segment_cells(np.array([0.5, 0.5]), np.array([3.5, 1.5]))
    assert list(zip(rows.tolist(), cols.tolist(), strict=True)) == [(0, 0), (0, 1), (1, 2), (1, 3)]
    # random segments against shapely: the cells whose square the segment runs through for a
    # positive length (short corner chords included, which sampling would miss)
    rng = np.random.default_rng(7)
    for _ in range(300):
        start, end = rng.uniform(0, 6, 2), rng.uniform(0, 6, 2)
        segment = LineString([start, end])
        expected = {
            (r, c)
            for r in range(7)
            for c in range(7)
            if segment.intersection(box(c, r, c + 1, r + 1)).length > 1e-9
        }
        rows, cols = segment_cells(start, end)
        assert set(zip(rows.tolist(), cols.tolist(), strict=True)) == expected


def test_first_day_takes_the_first_window_and_at_most_24_hours():
    """The first flying day: the sorties that take off in the first window (daylight), or in
    its first 24 h when it spans the horizon; sorted by take-off."""
    from dronego.campaign.summary import first_day

    schedule = pd.DataFrame(
        {
            "base": [2, 1, 1, 1, 3],
            "drone": [1, 1, 2, 1, 1],
            "takeoff_h": [1.0, 0.5, 1.0, 13.5, 23.0],
        }
    )
    daylight = pd.DataFrame({"start_h": [24.0 - 0.15, 0.0], "end_h": [36.7, 12.7]})
    picked = first_day(schedule, daylight)
    assert picked[["base", "drone", "takeoff_h"]].values.tolist() == [
        [1, 1, 0.5],
        [1, 2, 1.0],
        [2, 1, 1.0],
    ]
    round_the_clock = pd.DataFrame({"start_h": [0.0], "end_h": [72.0]})
    assert first_day(schedule, round_the_clock)["takeoff_h"].tolist() == [0.5, 1.0, 1.0, 13.5, 23.0]
    assert first_day(schedule.assign(takeoff_h=schedule["takeoff_h"] + 24), round_the_clock).empty
    assert first_day(schedule.iloc[:0], daylight).empty


# ---------------------------------------------------------------------------- shared timeline


def reference_schedule(pools, drones, importance, width, settings_, flown_m=None):
    """A copy of schedule_campaign as it was before the deliveries shared its drones (no busy
    intervals, no least gain), kept as the reference the new one must equal."""
    import heapq

    from dronego.campaign.schedule import SCHEDULE_COLUMNS, SCHEDULE_TYPES, filmed_cells

    def window_at(windows, t):
        for i, (_, end) in enumerate(windows):
            if t < end - 1e-9:
                return i
        return None

    class Candidates:
        def __init__(self, pool):
            cells = [filmed_cells(r, width) for r in pool.routes]
            roads = [c[importance[c] > 0] for c in cells]
            self.own = np.array([float(importance[c].sum()) for c in roads])
            keep = np.flatnonzero([len(c) > 0 for c in roads])
            self.index = keep
            self.cells = np.concatenate([roads[i] for i in keep]) if len(keep) else np.zeros(0, int)
            sizes = np.array([len(roads[i]) for i in keep], dtype=np.int64)
            self.starts = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)
            self.weights = importance[self.cells]
            self.left = np.ones(len(keep), dtype=bool)

        def gains(self, filmed):
            if not len(self.index):
                return np.zeros(0)
            return np.add.reduceat(np.where(filmed[self.cells], 0.0, self.weights), self.starts)

    importance = np.asarray(importance, dtype=float).ravel()
    windows = settings_.flight_windows()
    candidates = {b: Candidates(pools[b]) for b in sorted(pools)}
    flights = {b: np.full(len(candidates[b].index), np.nan) for b in candidates}
    filmed = np.zeros(importance.size, dtype=bool)
    free = [(0.0, int(b), d) for b in sorted(drones) if b in pools for d in range(1, drones[b] + 1)]
    heapq.heapify(free)
    count, rows, flown = {}, [], []
    while free:
        takeoff, base, drone = heapq.heappop(free)
        at = window_at(windows, takeoff)
        if at is None:
            continue
        if takeoff < windows[at][0]:
            heapq.heappush(free, (windows[at][0], base, drone))
            continue
        pool, cand, flight_m = pools[base], candidates[base], flights[base]
        room_m = (windows[at][1] - takeoff) * settings_.speed_kmh * 1e3
        gains = np.where(cand.left, cand.gains(filmed), -1.0)
        pick = None
        while True:
            fits = (gains > 0) & ~(flight_m > room_m)
            if not fits.any():
                break
            best = int(np.argmax(np.where(fits, gains, -1.0)))
            if np.isnan(flight_m[best]):
                route = pool.routes[cand.index[best]]
                length = pool.length_m[cand.index[best]]
                flight_m[best] = float(length if flown_m is None else flown_m(route))
                continue
            pick = best
            break
        if pick is None:
            if at + 1 < len(windows):
                heapq.heappush(free, (windows[at + 1][0], base, drone))
            continue
        cand.left[pick] = False
        route = pool.routes[cand.index[pick]]
        filmed[filmed_cells(route, width)] = True
        landing = takeoff + settings_.sortie_hours(float(flight_m[pick]))
        count[base, drone] = count.get((base, drone), 0) + 1
        rows.append(
            {
                "base": base,
                "drone": drone,
                "sortie": count[base, drone],
                "candidate": int(pool.ids[cand.index[pick]]),
                "takeoff_h": takeoff,
                "landing_h": landing,
                "takeoff_local": settings_.local(takeoff),
                "landing_local": settings_.local(landing),
                "length_km": float(pool.length_m[cand.index[pick]]) / 1000.0,
                "flight_km": float(flight_m[pick]) / 1000.0,
                "own_coverage": float(cand.own[cand.index[pick]]),
                "new_coverage": float(gains[pick]),
            }
        )
        flown.append(np.asarray(route, dtype=np.int64))
        heapq.heappush(free, (landing + settings_.turnaround_min / 60.0, base, drone))
    return pd.DataFrame(rows, columns=SCHEDULE_COLUMNS).astype(SCHEDULE_TYPES), flown


@given(st.one_of(pools_and_drones(), windowed_pools()))
@settings(max_examples=300, deadline=None)
def test_without_deliveries_or_least_gain_the_schedule_is_the_one_before_them(case):
    importance, pools, drones, settings_ = case

    def flown(route):
        return 1.1 * len(route) * 1000.0

    expected, expected_routes = reference_schedule(
        pools, drones, importance, 10**6, settings_, flown
    )
    for busy, least in ((None, None), ({}, {b: 0.0 for b in pools})):
        got, routes = schedule_campaign(
            pools, drones, importance, 10**6, settings_, flown, busy=busy, min_gain=least
        )
        pd.testing.assert_frame_equal(got, expected)
        assert len(routes) == len(expected_routes)
        assert all(np.array_equal(a, b) for a, b in zip(routes, expected_routes, strict=True))


def test_the_campaign_flies_after_the_deliveries_of_its_drone_and_without_them(tmp_path):
    from dronego.campaign.inputs import CampaignRunSettings
    from dronego.campaign.run import CampaignOutputs, fly_campaign, run_campaign

    field = two_loops()
    write_field(field, tmp_path / "field.tif")
    pd.DataFrame({"base": [1], "row": [BASE[0]], "col": [BASE[1]]}).to_csv(
        tmp_path / "bases.csv", index=False
    )
    pd.DataFrame({"base": [1], "drone": ["B"], "count": [1], "role": ["reconnaissance"]}).to_csv(
        tmp_path / "fleet.csv", index=False
    )
    paths = (tmp_path / "field.tif", tmp_path / "bases.csv", tmp_path / "fleet.csv")
    sorties = SortieSettings(schedule=two_sorties(), planner=planner_settings(), method="joint")
    run_sorties(1, *paths, sorties, tmp_path / "pool.parquet")
    settings_ = CampaignRunSettings(
        schedule=CampaignSettings(hours=6.0, turnaround_min=30.0, speed_kmh=SPEED),
        budget_m=BUDGET,
        drone="B",
    )
    # drone B 1 delivers from 0 to 1 h; drone F 1 of the same base (another type) from
    # 1.5 to 3 h, which the campaign does not see
    deliveries = pd.DataFrame(
        {
            "drone_type": ["B", "F"],
            "base": [1, 1],
            "drone": [1, 1],
            "takeoff_h": [0.0, 1.5],
            "landing_h": [1.0, 3.0],
        }
    )
    deliveries.to_csv(tmp_path / "deliveries.csv", index=False)
    shared = CampaignOutputs.in_folder(tmp_path / "shared")
    table = run_campaign(
        "planner",
        [tmp_path / "pool.parquet"],
        *paths,
        settings_,
        shared,
        deliveries=tmp_path / "deliveries.csv",
    )
    alone = CampaignOutputs.in_folder(tmp_path / "alone")
    without = run_campaign("planner", [tmp_path / "pool.parquet"], *paths, settings_, alone)
    # the campaign starts after the delivery and its turnaround (1.5 h): every sortie a
    # campaign without deliveries flies, 1.5 h later
    assert len(table) == len(without) == 2
    assert table["takeoff_h"].tolist() == pytest.approx((without["takeoff_h"] + 1.5).tolist())
    assert table["candidate"].tolist() == without["candidate"].tolist()
    curve = pd.read_csv(shared.curve)
    no_deliveries = pd.read_csv(shared.curve_no_deliveries)
    assert list(no_deliveries.columns) == list(curve.columns)
    pd.testing.assert_frame_equal(no_deliveries, pd.read_csv(alone.curve))
    pd.testing.assert_frame_equal(pd.read_csv(alone.curve_no_deliveries), pd.read_csv(alone.curve))
    later = curve["hours"] > 0
    assert curve.loc[later, "hours"].tolist() == pytest.approx(
        (no_deliveries.loc[later, "hours"] + 1.5).tolist()
    )
    deliveries.drop(columns="landing_h").to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(InputDataError, match=r"bad\.csv: the delivery schedule lacks the columns"):
        run_campaign(
            "planner",
            [tmp_path / "pool.parquet"],
            *paths,
            settings_,
            CampaignOutputs.in_folder(tmp_path / "bad"),
            deliveries=tmp_path / "bad.csv",
        )
    # a sortie filming less than min_new_share of its base's reach is not flown: the east
    # loop is 1/3 of the reach's importance (weight 1 against the west's 2)
    pool = read_pool(pd.read_parquet(tmp_path / "pool.parquet"))
    for share, flown in ((0.3, 2), (0.4, 1)):
        schedule, routes, _ = fly_campaign(
            {1: pool}, {1: 1}, field, {1: BASE}, settings_.schedule, BUDGET, min_new_share=share
        )
        assert len(schedule) == flown
        assert loop_cells(field, WEST) <= set(routes[0].tolist())


def test_the_summary_puts_the_hours_without_deliveries_beside_those_with_them():
    curve = four_point_curve()
    # without the deliveries: 50 % at 1 h, 80 % at 25 h, 95 % never; the walk has no curve
    alone = curve.assign(hours=[0.0, 1.0, 25.0, 28.0], share=[0.1, 0.5, 0.8, 0.9])
    walk = curve.assign(source="walk")
    schedules = pd.DataFrame({"source": ["planner"], "base": [1], "length_km": [40.0]})
    both = pd.concat([curve, walk], ignore_index=True)
    summary = campaign_summary(schedules, both, [0.5, 0.8, 0.95], 72.0, clock_at(), alone)
    columns = list(summary.columns)
    for t in ("50", "80", "95"):
        assert columns.index(f"hours_to_{t}_no_deliveries") == columns.index(f"hours_to_{t}") + 1
    row = summary.iloc[0]
    assert [row["hours_to_50_no_deliveries"], row["hours_to_80_no_deliveries"]] == [1.0, 25.0]
    assert math.isnan(row["hours_to_95_no_deliveries"])
    assert [row["hours_to_50"], row["hours_to_80"], row["hours_to_95"]] == [2.0, 26.5, 30.0]
    assert math.isnan(summary.iloc[1]["hours_to_50_no_deliveries"]), "no curve of the walk's"
    assert "hours_to_50_no_deliveries" not in campaign_summary(schedules, curve, [0.5], 72.0)
