"""Loads split to reach and ranges at the flown speed (dronego.fleet.loads, docs/model.md
sections 3 and 13), against hand-computed values and a brute force over every partition."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from dronego.errors import InputDataError
from dronego.fleet.loads import (
    best_splits,
    check_carriable,
    load_splits,
    range_speeds_kmh,
    reach_options,
    split_margin,
)
from dronego.fleet.ranges import compute_ranges


def partitions(items):
    """Every partition of a list of labelled items into non-empty blocks."""
    if not items:
        yield []
        return
    first, rest = items[0], items[1:]
    for part in partitions(rest):
        for i in range(len(part)):
            yield [*part[:i], [first, *part[i]], *part[i + 1 :]]
        yield [[first], *part]


@pytest.mark.parametrize("seed", range(40))
def test_best_splits_match_a_brute_force_over_partitions(seed):
    rng = np.random.default_rng(seed)
    types = int(rng.integers(1, 4))
    demand = [int(v) for v in rng.integers(0, 3, types)]
    if sum(demand) == 0:
        demand[0] = 1
    weights = [float(v) for v in rng.integers(1, 6, types)]
    cap = float(rng.integers(3, 12))
    limit = [int(v) for v in rng.integers(1, 3, types)]  # a "bay" holding at most limit[t]

    def fits(counts):
        load = sum(c * w for c, w in zip(counts, weights, strict=True))
        return load <= cap and all(c <= m for c, m in zip(counts, limit, strict=True))

    got = best_splits(demand, weights, fits)
    items = [t for t, d in enumerate(demand) for _ in range(d)]
    expected: dict[int, float] = {}
    for part in partitions(items):
        counts = [tuple(block.count(t) for t in range(types)) for block in part]
        if all(fits(c) for c in counts):
            heaviest = max(sum(c * w for c, w in zip(b, weights, strict=True)) for b in counts)
            n = len(part)
            expected[n] = min(expected.get(n, np.inf), heaviest)
    assert {n: v[0] for n, v in got.items()} == pytest.approx(expected)
    for n, (heaviest, parts) in got.items():
        assert len(parts) == n and all(fits(p) for p in parts)
        assert [sum(x) for x in zip(*parts, strict=True)] == demand
        loads = [sum(c * w for c, w in zip(p, weights, strict=True)) for p in parts]
        assert max(loads) == pytest.approx(heaviest)


def test_prch_splits_follow_the_bays(fleet, destinations):
    splits = load_splits(destinations, fleet).set_index(["destination", "drone", "sorties"])
    # PRCH's day (2 MED1, 1 MED2, 2 MED3: 12 lb) is over drone B's 8 lb payload in one sortie,
    # and no two sorties fit bay 1 (8 x 10 x 14 in): two MED1 fill 14 x 7 x 10 and leave no
    # room for the MED2 (5 x 8 x 5), so three sorties it is, the heaviest MED2 + MED3 (5 lb)
    assert not splits.loc[("PRCH", "B", 1), "feasible"]
    assert not splits.loc[("PRCH", "B", 2), "feasible"]
    assert splits.loc[("PRCH", "B", 3), "max_load_lb"] == 5.0
    # drone F's bay 2 takes the whole day (12 lb), or two sorties of 6 lb
    assert splits.loc[("PRCH", "F", 1), "max_load_lb"] == 12.0
    assert splits.loc[("PRCH", "F", 2), "loads_lb"] == "6;6"
    # HIMA's 2 MED1 + MED3 does not fit bay 1 (a known answer of section 4); two sorties do
    assert not splits.loc[("HIMA", "B", 1), "feasible"]
    assert splits.loc[("HIMA", "B", 2), "max_load_lb"] == 4.0


def test_ranges_at_72_kmh_against_hand_computed_values(fleet, destinations):
    speeds = range_speeds_kmh(fleet, 20.0)
    assert speeds["B"] == pytest.approx(72.0) and speeds["A"] == pytest.approx(40.0)
    ranges = compute_ranges(destinations, fleet, 1.3, speeds).set_index(["destination", "drone"])
    # F with 12 lb (PRCH): D = (12 - 28.6) / (12 - 57.2) * 72 * 24 / 30 = 21.15 km, reach 10.58
    assert ranges.loc[("PRCH", "F"), "reach_round_trip_km"] == pytest.approx(10.58, abs=5e-3)
    assert ranges.loc[("PRCH", "F"), "D_catalogue_km"] == pytest.approx(23.21, abs=5e-3)
    # B with 5 lb (CMC: MED1 + MED3): 36.00 km at 79 km/h, so 36.00 * 72 / 79 at 72 km/h
    assert ranges.loc[("CMC", "B"), "D_km"] == pytest.approx(36.00 * 72 / 79, abs=5e-3)
    assert ranges.loc[("CMC", "B"), "D_catalogue_km"] == pytest.approx(36.00, abs=5e-3)
    splits = load_splits(destinations, fleet)
    reach = reach_options(splits, fleet, 1.3, speeds, "round_trip", 0.1)
    reach = reach.set_index(["destination", "drone", "sorties"])
    assert reach.loc[("PRCH", "F", 1), "radius_km"] == pytest.approx(10.58 * 0.9, abs=5e-3)
    # two 6 lb sorties of F: (6 - 28.6) / (6 - 57.2) * 57.6 / 2 = 12.71 km before the reserve
    assert reach.loc[("PRCH", "F", 2), "radius_km"] == pytest.approx(12.71 * 0.9, abs=5e-3)


def test_split_margin_takes_the_fewest_sorties_that_reach():
    radii = np.array([10.0, 12.0, np.nan, 14.0])
    margin, sorties = split_margin(radii, np.array([9.0, 11.0, 13.5, 15.0]))
    assert sorties.tolist() == [1, 2, 4, 0]
    assert margin == pytest.approx([1.0, 1.0, 0.5, -1.0])


def test_one_sortie_per_day_without_splitting(fleet, destinations):
    one = load_splits(destinations, fleet, split=False)
    assert set(one["sorties"]) == {1}
    full = load_splits(destinations, fleet)
    merged = one.merge(full, on=["destination", "drone", "sorties"], suffixes=("", "_full"))
    assert (merged["feasible"] == merged["feasible_full"]).all()
    pd.testing.assert_series_equal(
        merged["max_load_lb"], merged["max_load_lb_full"], check_names=False
    )
    assert len(list(itertools.islice(partitions([1, 2, 3]), 10))) == 5  # Bell number B3


def test_a_demand_no_drone_can_carry_even_split_is_an_error(fleet, destinations):
    heavy = fleet.packages.copy()
    heavy.loc["MED3", "weight_lb"] = 30.0  # over every drone's payload
    tables = type(fleet)(fleet.drones, fleet.bays, heavy, fleet.container)
    splits = load_splits(destinations, tables)
    with pytest.raises(InputDataError, match=r"dests\.csv: no drone can carry .* MED3 \(30 lb\)"):
        check_carriable(splits, tables, "dests.csv")
    check_carriable(load_splits(destinations, fleet), fleet, "dests.csv")  # today's: fine
