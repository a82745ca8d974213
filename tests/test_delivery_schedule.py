"""The daily delivery schedule, its days and windows, the surge capacity, and the campaign
flown in the time the deliveries leave on a shared drone (docs/model.md section 13).

Expectations are hand-computed or recomputed independently: the schedule's invariants from
its rows, the days from the local calendar, the surge multiple by enumerating every
assignment of sorties to drones and windows."""

from __future__ import annotations

import datetime as dt
import itertools
import math
from zoneinfo import ZoneInfo

import numpy as np
import pandas as pd
import pytest

from dronego.campaign.daylight import Clock, flying_windows, parse_start
from dronego.campaign.schedule import CampaignSettings, Pool, schedule_campaign
from dronego.delivery.schedule import (
    DELIVERY_COLUMNS,
    DeliveryDay,
    DeliverySortie,
    busy_intervals,
    delivery_days,
    delivery_windows,
    schedule_deliveries,
)
from dronego.delivery.surge import surge_multiple
from dronego.errors import ConfigError, InputDataError

PR_BBOX = (-67.3, 17.9, -65.2, 18.6)
EPS = 1e-9


def clock_at(start="2017-09-21T06:00", zone="America/Puerto_Rico"):
    return Clock(parse_start(start, ZoneInfo(zone)))


def sortie(base, destination, packages, out_h, back_h, load=5.0, plan=None):
    return DeliverySortie(
        base=base,
        destination=destination,
        packages=packages,
        load_lb=load,
        out_h=out_h,
        back_h=back_h,
        path_km=out_h * 72.0,
        back_km=back_h * 72.0,
        margin_km=1.0,
        out_plan=plan or f"{destination}_out.plan",
        back_plan=f"{destination}_back.plan",
    )


def parse_packages(text):
    """``MED1:2;MED3:1`` -> {"MED1": 2, "MED3": 1}, read independently of the library."""
    if not isinstance(text, str) or not text:
        return {}
    return {k: int(v) for k, v in (item.split(":") for item in text.split(";"))}


# ---------------------------------------------------------------------------- the schedule


def test_a_hand_computed_schedule_of_two_days():
    # 10 min unload, 30 min turnaround; sorties of 1.0667 h (A), 0.7667 h (B), 1.2667 h (C)
    sorties = {
        1: [
            sortie(1, "A", {"MED1": 2, "MED2": 0, "MED3": 1}, 0.5, 0.4),
            sortie(1, "B", {"MED1": 1}, 0.3, 0.3),
            sortie(1, "C", {"MED3": 3, "MED1": 1}, 0.6, 0.5),
        ]
    }
    days = [DeliveryDay(1, "", ((0.0, 3.0),)), DeliveryDay(2, "", ((24.0, 27.0),))]
    table = schedule_deliveries(sorties, {1: 2}, days, 10.0, 30.0, None)
    assert list(table.columns) == DELIVERY_COLUMNS
    a, b, c = 0.5 + 1 / 6 + 0.4, 0.3 + 1 / 6 + 0.3, 0.6 + 1 / 6 + 0.5
    # day 1: A on drone 1 and B on drone 2 at 0 h; C on drone 2, free first (B + 0.5 h)
    # day 2: the same, C at 24 + b + 0.5 h on drone 2 (drone 1 is free at 24 + a + 0.5)
    expected = [
        (1, 1, 1, "A", 0.0),
        (1, 2, 1, "B", 0.0),
        (1, 2, 2, "C", b + 0.5),
        (2, 1, 2, "A", 24.0),
        (2, 2, 3, "B", 24.0),
        (2, 2, 4, "C", 24.0 + b + 0.5),
    ]
    got = table[["day", "drone", "sortie", "destination", "takeoff_h"]]
    assert [tuple(r)[:4] for r in got.itertuples(index=False)] == [e[:4] for e in expected]
    assert table["takeoff_h"].tolist() == pytest.approx([e[4] for e in expected])
    landing = [a, b, b + 0.5 + c, 24 + a, 24 + b, 24 + b + 0.5 + c]
    assert table["landing_h"].tolist() == pytest.approx(landing)
    assert table["arrival_h"].iloc[0] == pytest.approx(0.5)
    assert table["departure_h"].iloc[0] == pytest.approx(0.5 + 1 / 6)
    # packages in the given order, zero counts left out
    assert table["packages"].tolist()[:3] == ["MED1:2;MED3:1", "MED1:1", "MED3:3;MED1:1"]
    assert table["out_plan"].iloc[0] == "A_out.plan" and table["back_plan"].iloc[2] == "C_back.plan"
    assert (table["takeoff_local"] == "").all() and (table["date"] == "").all()
    assert table["path_km"].iloc[0] == pytest.approx(36.0)


def random_case(rng):
    """Bases with 1 to 3 drones and 1 to 5 sorties a day, 2 or 3 days of 1 or 2 windows."""
    bases = list(range(1, int(rng.integers(1, 4)) + 1))
    names = ["MED1", "MED2", "MED3"]
    sorties, drones = {}, {}
    for b in bases:
        drones[b] = int(rng.integers(1, 4))
        sorties[b] = [
            sortie(
                b,
                f"D{int(rng.integers(1, 4))}",
                {n: int(rng.integers(0, 3)) for n in names},
                float(rng.uniform(0.05, 0.8)),
                float(rng.uniform(0.05, 0.8)),
                float(rng.uniform(1, 8)),
                plan=f"{b}-{i}",
            )
            for i in range(int(rng.integers(1, 6)))
        ]
    days = []
    for k in range(int(rng.integers(2, 4))):
        cuts = np.sort(rng.uniform(0, 24, 2 * int(rng.integers(1, 3))))
        windows = tuple(
            (24 * k + cuts[2 * i], 24 * k + cuts[2 * i + 1]) for i in range(len(cuts) // 2)
        )
        days.append(DeliveryDay(k + 1, "", windows))
    return sorties, drones, days, float(rng.choice([0, 5, 10])), float(rng.choice([0, 15, 30]))


def check_deliveries(table, sorties, drones, days, unload_min, turnaround_min):
    """Every invariant of a delivery schedule, recomputed from its rows and inputs."""
    turnaround, unload = turnaround_min / 60, unload_min / 60
    windows = {d.day: d.windows for d in days}
    by_plan = {s.out_plan: s for own in sorties.values() for s in own}
    assert list(table.columns) == DELIVERY_COLUMNS
    order = table[["takeoff_h", "base", "drone"]].to_records(index=False).tolist()
    assert order == sorted(order), "rows in take-off order (ties: base, drone)"
    for row in table.itertuples():
        assert 1 <= row.drone <= drones[row.base], "no drone above the drones given"
        s = by_plan[row.out_plan]
        assert row.arrival_h == pytest.approx(row.takeoff_h + s.out_h), "out, loaded"
        assert row.departure_h == pytest.approx(row.arrival_h + unload), "unload time"
        assert row.landing_h == pytest.approx(row.departure_h + s.back_h), "back, empty"
        assert (row.load_lb, row.path_km, row.destination) == (s.load_lb, s.path_km, s.destination)
        inside = [
            (b, e)
            for b, e in windows[row.day]
            if b - EPS <= row.takeoff_h and row.landing_h <= e + EPS
        ]
        assert inside, f"a sortie outside its day's windows: {row}"
    for _, own in table.groupby(["base", "drone"]):
        own = own.sort_values("takeoff_h")
        assert own["sortie"].tolist() == list(range(1, len(own) + 1))
        gaps = own["takeoff_h"].to_numpy()[1:] - own["landing_h"].to_numpy()[:-1]
        assert (gaps >= turnaround - EPS).all(), (
            "two sorties of a drone overlap or skip the turnaround"
        )
    for day in days:
        for base, own in sorties.items():
            flown = table[(table["day"] == day.day) & (table["base"] == base)]
            assert len(flown) == len(own), "every sortie of the day flies, once"
            for destination in {s.destination for s in own}:
                expected: dict[str, int] = {}
                for s in own:
                    if s.destination == destination:
                        for name, n in s.packages.items():
                            if n:
                                expected[name] = expected.get(name, 0) + n
                got: dict[str, int] = {}
                for text in flown.loc[flown["destination"] == destination, "packages"]:
                    for name, n in parse_packages(text).items():
                        got[name] = got.get(name, 0) + n
                assert got == expected, (day.day, base, destination)
            assert sorted(flown["out_plan"]) == sorted(s.out_plan for s in own)
            # as early as possible: the base's first sortie of the day takes off at the
            # start of the first window that holds it, when a drone is free by then
            first = flown[flown["out_plan"] == own[0].out_plan].iloc[0]
            hours = own[0].out_h + unload + own[0].back_h
            start = next(b for b, e in day.windows if e - b >= hours - EPS)
            earlier = table[(table["base"] == base) & (table["day"] < day.day)]
            last = earlier.groupby("drone")["landing_h"].max() + turnaround
            frees = [last.get(d, -math.inf) for d in range(1, drones[base] + 1)]
            if min(frees) <= start:
                assert first["takeoff_h"] == pytest.approx(start)


def test_the_schedule_keeps_its_invariants_on_random_cases():
    rng = np.random.default_rng(2024)
    scheduled = 0
    for _ in range(150):
        sorties, drones, days, unload, turnaround = random_case(rng)
        try:
            table = schedule_deliveries(sorties, drones, days, unload, turnaround, None)
        except InputDataError as error:
            assert "windows too short" in str(error) or "do not fit its windows" in str(error)
            continue
        scheduled += 1
        check_deliveries(table, sorties, drones, days, unload, turnaround)
        # a sortie takes off as soon as its drone is free, or at a window's start
        for (_, _), own in table.groupby(["base", "drone"]):
            own = own.sort_values("takeoff_h")
            free = [-math.inf, *(own["landing_h"].to_numpy()[:-1] + turnaround / 60)]
            for t, f, day in zip(own["takeoff_h"], free, own["day"], strict=True):
                starts = [b for b, _ in {d.day: d for d in days}[day].windows]
                assert any(t == pytest.approx(s) for s in starts) or t == pytest.approx(f)
    assert scheduled >= 50


def test_the_earliest_drone_takes_each_sortie_lower_number_on_ties():
    # three drones, four 1 h sorties: 1, 2, 3 at 0 h; the fourth on drone 1 at 1.25 h
    sorties = {2: [sortie(2, f"D{i}", {"MED1": 1}, 0.5, 0.5) for i in range(4)]}
    table = schedule_deliveries(sorties, {2: 3}, [DeliveryDay(1, "", ((0.0, 5.0),))], 0, 15, None)
    assert table["drone"].tolist() == [1, 2, 3, 1]
    assert table["takeoff_h"].tolist() == pytest.approx([0, 0, 0, 1.25])


def test_a_sortie_waits_for_the_next_window_and_turnarounds_carry_across_days():
    # a window of 0.9 h then one of 2 h; sorties of 0.8 h on one drone, 30 min turnaround:
    # the first at 0; the second does not fit before 0.9 (1.3 to 2.1): at 2.0, the next
    # window's start; on day 2, the window opens at 2.5 h after day 1's last landing (2.8 h)
    sorties = {1: [sortie(1, "X", {"MED1": 1}, 0.4, 0.4), sortie(1, "Y", {"MED1": 1}, 0.4, 0.4)]}
    days = [DeliveryDay(1, "", ((0.0, 0.9), (2.0, 4.0))), DeliveryDay(2, "", ((3.0, 6.0),))]
    table = schedule_deliveries(sorties, {1: 1}, days, 0, 30, None)
    assert table["takeoff_h"].tolist() == pytest.approx([0.0, 2.0, 3.3, 4.6])


def test_windows_too_short_and_days_too_full_are_errors_naming_base_and_day():
    sorties = {3: [sortie(3, "HPS", {"MED1": 1}, 0.6, 0.6)]}
    short = [DeliveryDay(1, "", ((0.0, 2.0),)), DeliveryDay(2, "", ((24.0, 25.0), (26.0, 26.5)))]
    with pytest.raises(
        InputDataError,
        match=r"windows too short for one delivery: base 3, destination HPS, day 2: the "
        r"sortie takes 1\.367 h, the day's longest window 1\.000 h",
    ):
        schedule_deliveries(sorties, {3: 1}, short, 10, 30, None)
    full = {3: [sortie(3, d, {"MED1": 1}, 0.4, 0.4) for d in ("HPS", "HIMA", "HIMA")]}
    with pytest.raises(
        InputDataError, match=r"base 3, day 1: 2 of the day's 3 delivery sorties do not fit"
    ) as error:
        schedule_deliveries(full, {3: 1}, [DeliveryDay(1, "", ((0.0, 1.5),))], 0, 30, None)
    assert "HIMA x2" in str(error.value)
    with pytest.raises(InputDataError, match=r"base 3 has 1 delivery sorties a day but no"):
        schedule_deliveries(sorties, {3: 0}, short[:1], 0, 30, None)
    with pytest.raises(ConfigError, match=r"delivery\.unload_min"):
        schedule_deliveries(sorties, {3: 1}, short[:1], -1, 30, None)


def test_local_times_and_busy_intervals():
    clock = clock_at()
    sorties = {1: [sortie(1, "HPA", {"MED1": 1}, 0.25, 0.25)] * 2}
    days = delivery_days(clock, 48.0, ((1.0, 12.0), (25.0, 36.0)))
    table = schedule_deliveries(sorties, {1: 2}, days, 0, 30, clock)
    assert table["takeoff_local"].tolist() == [
        "2017-09-21T07:00:00-04:00",
        "2017-09-21T07:00:00-04:00",
        "2017-09-22T07:00:00-04:00",
        "2017-09-22T07:00:00-04:00",
    ]
    assert table["landing_local"].iloc[0] == "2017-09-21T07:30:00-04:00"
    assert table["date"].tolist() == ["2017-09-21"] * 2 + ["2017-09-22"] * 2
    busy = busy_intervals(table)
    assert list(busy) == [(1, 1), (1, 2)]
    assert busy[1, 1] == [(1.0, 1.5), (25.0, 25.5)]


# ---------------------------------------------------------------------------- days, windows


def test_delivery_days_on_the_puerto_rico_clock():
    clock = clock_at()
    daylight = flying_windows(clock, 72.0, "daylight", PR_BBOX)
    days = delivery_days(clock, 72.0, daylight)
    assert [(d.day, d.date) for d in days] == [
        (1, "2017-09-21"),
        (2, "2017-09-22"),
        (3, "2017-09-23"),
    ]
    for d in days:
        assert len(d.windows) == 1, "one daylight window a day"
        (begin, end), date = d.windows[0], dt.date.fromisoformat(d.date)
        assert clock.at(begin).date() == date == clock.at(end).date()
        # civil dawn and dusk in San Juan in late September: about 06:25 and 19:10
        assert clock.at(begin).hour in (5, 6) and clock.at(end).hour in (18, 19)
    # round the clock: cut at the local midnights (18 h and 42 h after 06:00); the hours
    # after the third midnight (66 to 72 h, a fourth date) belong to no day
    days = delivery_days(clock, 72.0, None)
    assert [d.windows for d in days] == [((0.0, 18.0),), ((18.0, 42.0),), ((42.0, 66.0),)]
    # a window across midnight is cut there, each piece on the date it starts on
    days = delivery_days(clock, 48.0, ((15.0, 20.0),))
    assert [d.windows for d in days] == [((15.0, 18.0),), ((18.0, 20.0),)]
    # without a clock, day k covers [24(k - 1), 24 k); 30 h make two days
    days = delivery_days(None, 30.0, ((20.0, 26.0),))
    assert [(d.day, d.date, d.windows) for d in days] == [
        (1, "", ((20.0, 24.0),)),
        (2, "", ((24.0, 26.0),)),
    ]


def test_delivery_days_count_real_hours_across_a_change_of_offset():
    # New York falls back on 2017-11-05: that local day lasts 25 h
    clock = clock_at("2017-11-04T06:00", "America/New_York")
    days = delivery_days(clock, 72.0, None)
    assert [d.date for d in days] == ["2017-11-04", "2017-11-05", "2017-11-06"]
    assert [d.windows for d in days] == [((0.0, 18.0),), ((18.0, 43.0),), ((43.0, 67.0),)]


def test_delivery_windows_resolve_every_setting():
    clock = clock_at()
    daylight = flying_windows(clock, 72.0, "daylight", PR_BBOX)
    campaign = ((0.0, 5.0), (24.0, 29.0))
    assert delivery_windows("campaign", clock, 72.0, campaign, PR_BBOX) == campaign
    assert delivery_windows("campaign", clock, 72.0, None, PR_BBOX) is None
    assert delivery_windows(None, clock, 72.0, campaign, PR_BBOX) is None
    assert delivery_windows("daylight", clock, 72.0, campaign, PR_BBOX) == daylight
    night = delivery_windows("night", clock, 72.0, campaign, PR_BBOX)
    # night and daylight tile the horizon: the night starts at each dusk, ends at each dawn
    tiles = sorted([*daylight, *night])
    assert tiles[0][0] == 0.0 and tiles[-1][1] == 72.0
    assert all(a[1] == pytest.approx(b[0]) for a, b in itertools.pairwise(tiles))
    # the horizon starts at 06:00 and ends at 06:00, after civil dawn (05:52): the nights
    # are from each dusk to the next dawn
    assert daylight[0][0] == 0.0 and daylight[-1][1] == 72.0
    assert night == tuple((a[1], b[0]) for a, b in itertools.pairwise(daylight))
    local = delivery_windows([["07:00", "09:30"]], clock, 48.0, None, PR_BBOX)
    assert local == ((1.0, 3.5), (25.0, 27.5))
    with pytest.raises(ConfigError, match=r"delivery\.windows: 'dusk' is not campaign"):
        delivery_windows("dusk", clock, 72.0, None, PR_BBOX)
    with pytest.raises(ConfigError, match=r"delivery\.windows\[0\]: start 09:00 is not before"):
        delivery_windows([["09:00", "08:00"]], clock, 72.0, None, PR_BBOX)
    with pytest.raises(ConfigError, match=r"delivery\.windows: 'night' needs local times"):
        delivery_windows("night", None, 72.0, None, PR_BBOX)


# ---------------------------------------------------------------------------- surge capacity


def brute_force_fits(items, drones, windows, turnaround):
    """Whether ``items`` (hours) fit: every assignment of each to a (drone, window), each
    drone's sorties flown back to back from each window's start, or its last landing plus the
    turnaround, whichever is later."""
    bins = [(d, w) for d in range(drones) for w in range(len(windows))]
    for assignment in itertools.product(range(len(bins)), repeat=len(items)):
        ok = True
        for d in range(drones):
            free = -math.inf
            for w, (begin, end) in enumerate(windows):
                mine = [items[k] for k, a in enumerate(assignment) if bins[a] == (d, w)]
                if not mine:
                    continue
                start = max(begin, free)
                landing = start + sum(mine) + turnaround * (len(mine) - 1)
                if landing > end + 1e-9:
                    ok = False
                    break
                free = landing + turnaround
            if not ok:
                break
        if ok:
            return True
    return False


def test_surge_multiple_against_a_brute_force_count():
    rng = np.random.default_rng(11)
    compared, positive, chained = 0, 0, 0
    while compared < 100:
        kinds = int(rng.integers(1, 4))
        durations = [float(x) for x in np.round(rng.uniform(0.2, 1.5, kinds), 3)]
        drones, n_windows = int(rng.integers(1, 3)), int(rng.integers(1, 3))
        cuts = np.sort(rng.uniform(0, 5, 2 * n_windows))
        windows = [(float(cuts[2 * i]), float(cuts[2 * i + 1])) for i in range(n_windows)]
        turnaround = float(rng.choice([0.0, 0.25, 0.5]))
        capacity = drones * sum(e - b + turnaround for b, e in windows)
        bound = int(capacity // sum(d + turnaround for d in durations))
        if bound * kinds > 7:
            continue  # keep the enumeration small
        compared += 1
        brute = 0
        while (brute + 1) * kinds <= 8 and brute_force_fits(
            durations * (brute + 1), drones, windows, turnaround
        ):
            brute += 1
        assert surge_multiple(durations, drones, windows, 60 * turnaround) == brute, (
            durations,
            drones,
            windows,
            turnaround,
        )
        positive += brute > 0
        chained += n_windows == 2 and windows[1][0] - windows[0][1] < turnaround
    assert positive >= 20 and chained >= 3, (positive, chained)


def test_surge_keeps_the_turnaround_between_windows_closer_than_it():
    # one drone, a 1 h sortie, windows 0-1.1 h and 1.2-2.3 h, 30 min turnaround: the first
    # lands at 1.0, the next may take off at 1.5 and would land at 2.5 > 2.3: once a day
    assert surge_multiple([1.0], 1, [(0.0, 1.1), (1.2, 2.3)], 30) == 1
    # with the windows 0.6 h apart, twice; a 15 min turnaround, twice too
    assert surge_multiple([1.0], 1, [(0.0, 1.1), (1.6, 2.7)], 30) == 2
    assert surge_multiple([1.0], 1, [(0.0, 1.1), (1.2, 2.3)], 15) == 2
    # three sorties (0.5, 0.5, 1.0 h) a day, two drones, 12 h, 30 min turnaround: each
    # sortie holds the drone 1.0, 1.0 and 1.5 h with its turnaround, a drone 12.5 h; 7 days
    # need 24.5 of the 25 h: one drone flies the 7 long and 2 short (12.5 h, the last landing
    # at 12.0 h), the other the 12 short left (12 h); 8 days would need 28 h
    assert surge_multiple([0.5, 0.5, 1.0], 2, [(0.0, 12.0)], 30) == 7
    assert surge_multiple([2.0], 3, [(0.0, 1.5)], 0) == 0, "longer than the window"
    assert surge_multiple([1.0, 1.0], 1, [(0.0, 1.5)], 0) == 0, "one day does not fit"
    with pytest.raises(InputDataError, match="no delivery sorties"):
        surge_multiple([], 2, [(0.0, 1.0)], 30)


# ---------------------------------------------------------------------------- shared timeline

SPEED = 72.0


def random_campaign(rng):
    """Random pools on a line of cells, drones, windows and delivery intervals."""
    n_cells = int(rng.integers(20, 60))
    importance = rng.choice([0.0, 1.0, 1.5, 2.0], n_cells)
    pools, drones, busy = {}, {}, {}
    hours = float(rng.uniform(2.0, 8.0))
    for base in range(1, int(rng.integers(1, 4)) + 1):
        n = int(rng.integers(1, 10))
        routes = [rng.integers(0, n_cells, int(rng.integers(2, 10))) for _ in range(n)]
        lengths = rng.uniform(5_000, 50_000, n)
        pools[base] = Pool(routes, lengths, np.arange(100, 100 + n))
        drones[base] = int(rng.integers(1, 4))
        for drone in range(1, drones[base] + 1):
            starts = np.sort(rng.uniform(0, hours, int(rng.integers(0, 4))))
            spans = [(float(s), float(s + rng.uniform(0.1, 1.0))) for s in starts]
            if spans:
                busy[base, drone] = spans
    windows = None
    if rng.random() < 0.5:
        cuts = np.sort(rng.uniform(0, hours, 4))
        windows = ((float(cuts[0]), float(cuts[1])), (float(cuts[2]), float(cuts[3])))
    turnaround = float(rng.choice([0.0, 10.0, 30.0]))
    return importance, pools, drones, busy, CampaignSettings(hours, turnaround, SPEED, windows)


def test_the_campaign_keeps_the_turnaround_from_every_delivery_of_its_drone():
    rng = np.random.default_rng(5)
    flown = 0
    for _ in range(300):
        importance, pools, drones, busy, settings_ = random_campaign(rng)
        least = {b: float(rng.choice([0.0, 1.0, 3.0])) for b in pools}
        schedule, _ = schedule_campaign(
            pools, drones, importance, 10**6, settings_, busy=busy, min_gain=least
        )
        flown += len(schedule)
        t = settings_.turnaround_min / 60
        for row in schedule.itertuples():
            for start, end in busy.get((row.base, row.drone), ()):
                assert row.landing_h + t <= start + 1e-9 or end + t <= row.takeoff_h + 1e-9, (
                    row,
                    (start, end),
                )
            assert row.new_coverage >= least[row.base] - 1e-9, "a sortie gaining too little"
            assert row.new_coverage > 0
        # each drone's own sorties keep the turnaround too, and stay in the windows
        for _, own in schedule.groupby(["base", "drone"]):
            gaps = own["takeoff_h"].to_numpy()[1:] - own["landing_h"].to_numpy()[:-1]
            assert (gaps >= t - 1e-9).all()
        for row in schedule.itertuples():
            assert any(
                b - 1e-9 <= row.takeoff_h and row.landing_h <= e + 1e-9
                for b, e in settings_.flight_windows()
            )
    assert flown > 300


def test_a_drone_flies_in_the_room_a_delivery_leaves_then_after_it():
    # one drone, round the clock for 5 h, 15 min turnaround, a delivery from 1.0 to 2.0 h;
    # candidates of 0.5 h (cells 0-1, weight 2) and 0.8 h (cells 2-3, weight 3) at 72 km/h:
    # the better does not fit before 1.0 - 0.25 h: the 0.5 h one flies at 0; free at 0.75 h,
    # it has no room left: it waits until 2.0 + 0.25 h and flies the other
    importance = np.array([1.0, 1.0, 1.5, 1.5])
    pool = Pool([np.array([0, 1]), np.array([2, 3])], [0.5 * 72_000, 0.8 * 72_000], [1, 2])
    settings_ = CampaignSettings(5.0, 15.0, SPEED)
    schedule, _ = schedule_campaign(
        {1: pool}, {1: 1}, importance, 100, settings_, busy={(1, 1): [(1.0, 2.0)]}
    )
    assert schedule["candidate"].tolist() == [1, 2]
    assert schedule["takeoff_h"].tolist() == pytest.approx([0.0, 2.25])
    # a delivery at the start: the first take-off after it, plus the turnaround
    schedule, _ = schedule_campaign(
        {1: pool}, {1: 1}, importance, 100, settings_, busy={(1, 1): [(0.0, 1.0)]}
    )
    assert schedule["candidate"].tolist() == [2, 1]
    assert schedule["takeoff_h"].tolist() == pytest.approx([1.25, 1.25 + 0.8 + 0.25])
    # another drone's delivery does not touch it; a least gain of 2.5 leaves the first
    schedule, _ = schedule_campaign(
        {1: pool}, {1: 1}, importance, 100, settings_, busy={(1, 2): [(0.0, 5.0)]}
    )
    assert schedule["takeoff_h"].tolist() == pytest.approx([0.0, 1.05])
    schedule, _ = schedule_campaign(
        {1: pool}, {1: 1}, importance, 100, settings_, min_gain={1: 2.5}
    )
    assert schedule["candidate"].tolist() == [2]
    # a gain equal to the least counts: both fly
    schedule, _ = schedule_campaign(
        {1: pool}, {1: 1}, importance, 100, settings_, min_gain={1: 2.0}
    )
    assert schedule["candidate"].tolist() == [2, 1]


def test_busy_intervals_name_a_missing_column():
    with pytest.raises(InputDataError, match=r"lacks the columns \['landing_h'\]"):
        busy_intervals(pd.DataFrame({"base": [1], "drone": [1], "takeoff_h": [0.0]}))
