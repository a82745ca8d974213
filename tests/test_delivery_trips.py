"""A base's delivery sorties of a day (dronego.delivery.trips) and what a shortfall does
(dronego.delivery.run.report_shortfalls), against hand-computed ranges (docs/model.md
section 13)."""

from __future__ import annotations

import logging

import pytest

from dronego.delivery.run import flying_delivery_drones, report_shortfalls
from dronego.delivery.trips import Path, Shortfall, destination_sorties
from dronego.errors import InputDataError
from dronego.fleet.loads import load_splits, range_speeds_kmh, reach_options


def reach_at_72(fleet, destinations, reserve=0.1):
    splits = load_splits(destinations, fleet)
    speeds = range_speeds_kmh(fleet, 20.0)
    return splits, reach_options(splits, fleet, 1.3, speeds, "round_trip", reserve)


def b_radius_km(load_lb: float, reserve: float = 0.1) -> float:
    """Drone B's reach radius at 72 km/h, by hand: (l - 10.4) / (l - 20.8) * 72 * 40 / 30 / 2."""
    return (load_lb - 10.4) / (load_lb - 20.8) * 72 * 40 / 30 / 2 * (1 - reserve)


def sorties_to(fleet, destinations, destination, drone, path_km):
    splits, reach = reach_at_72(fleet, destinations)
    return destination_sorties(
        2, destination, drone, Path(path_km, path_km, path_km), splits, reach, fleet,
        k=1.3, range_speed_kmh=72.0, plan_speed_kmh=72.0, range_model="round_trip",
        reserve=0.1,
    )  # fmt: skip


def test_prch_with_drone_b_flies_three_sorties_with_their_own_margins(fleet, destinations):
    got = sorties_to(fleet, destinations, "PRCH", "B", 10.0)
    assert [s.load_lb for s in got] == [5.0, 4.0, 3.0]
    assert sum(s.packages.get("MED1", 0) for s in got) == 2
    assert sum(s.packages.get("MED3", 0) for s in got) == 2
    for s in got:
        assert s.margin_km == pytest.approx(b_radius_km(s.load_lb) - 10.0, abs=1e-9)
        assert s.out_h == pytest.approx(10.0 / 72.0) and s.back_h == pytest.approx(10.0 / 72.0)


def test_fewest_sorties_first_then_more_when_the_path_is_longer(fleet, destinations):
    # HIMA (2 MED1 + MED3, 7 lb) with drone F at 72 km/h and 10 % kept: one sortie (7 lb)
    # reaches (7 - 28.6) / (7 - 57.2) * 57.6 / 2 * 0.9 = 11.15 km, two (4 and 3 lb) 11.99 km,
    # three (3, 2 and 2 lb) 12.24 km; beyond that no split reaches
    assert len(sorties_to(fleet, destinations, "HIMA", "F", 11.0)) == 1
    two = sorties_to(fleet, destinations, "HIMA", "F", 11.5)
    assert sorted(s.load_lb for s in two) == [3.0, 4.0]
    assert len(sorties_to(fleet, destinations, "HIMA", "F", 12.1)) == 3
    short = sorties_to(fleet, destinations, "HIMA", "F", 12.5)
    assert isinstance(short, Shortfall)
    f_three = (3 - 28.6) / (3 - 57.2) * 72 * 24 / 30 / 2 * 0.9
    assert f_three == pytest.approx(12.24, abs=5e-3)
    assert short.range_km == pytest.approx(f_three, abs=1e-6)
    assert short.shortfall_km == pytest.approx(12.5 - f_three, abs=1e-6)


def test_a_shortfall_warns_or_stops_the_run_naming_destination_and_km(caplog):
    items = {1: [Shortfall(1, "PRCH", "F", 14.25, 13.6)]}
    with caplog.at_level(logging.WARNING):
        report_shortfalls(items, "warn")
    assert "PRCH" in caplog.text and "path 14.25 km, range 13.60 km" in caplog.text
    with pytest.raises(InputDataError, match=r"PRCH .* path 14\.25 km, range 13\.60 km"):
        report_shortfalls(items, "error")


def test_spares_do_not_fly():
    import pandas as pd

    fleet = pd.DataFrame(
        {
            "base": [1, 1, 2, 2],
            "drone": ["B", "H", "F", "B"],
            "role": ["delivery+reconnaissance", "tethered", "delivery", "reconnaissance"],
            "count": [4, 2, 2, 2],
        }
    )
    assert flying_delivery_drones(fleet, 1, 2) == 1  # 4 B for two roles, half of them spares
    assert flying_delivery_drones(fleet, 2, 2) == 1
    assert flying_delivery_drones(fleet, 2, 1) == 2
    assert flying_delivery_drones(fleet, 3, 2) == 0
