"""The reconnaissance campaign (docs/model.md section 10): the scheduler's invariants on random
pools, toy fields whose best campaign is known, both sources on the same toy, the outputs.

Every schedule here is checked against what is recomputed in this file from the pools with
Python sets: no drone flies two sorties at once, each take-off is at least the turnaround after
the drone's landing before, every sortie lands within the horizon and takes the candidate of
its base that adds the most of what no earlier sortie filmed.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dronego.campaign.exports import campaign_records, schedule_table, share_at
from dronego.campaign.pools import planner_pool, walk_pool
from dronego.campaign.reach import campaign_scopes
from dronego.campaign.schedule import (
    CampaignSettings,
    Pool,
    coverage_curve,
    hours_to,
    pool_shares,
    schedule_campaign,
)
from dronego.campaign.summary import campaign_summary
from dronego.errors import ConfigError
from dronego.export.flight import MissionSettings
from dronego.export.missions import PlanBuilder
from dronego.planner.plan import PlannerSettings, prepare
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
