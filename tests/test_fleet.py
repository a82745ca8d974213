"""Fleet tables, flight ranges (docs/model.md section 3) and drones per base."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dronego.errors import InputDataError
from dronego.fleet.cargo import cargo_bay_plans
from dronego.fleet.ranges import compute_ranges, max_flight_distance_km, round_trip_km
from dronego.fleet.selection import (
    delivery_choice,
    drone_margins,
    fleet_warnings,
    medicine_transfers,
    reconnaissance_drone,
    select_fleet,
)
from dronego.fleet.tables import read_fleet

CHECKS = [
    ("B", 5, 36.00),
    ("C", 5, 31.39),
    ("C", 7, 28.44),
    ("F", 7, 27.19),
    ("B", 4, 40.13),
    ("C", 4, 32.72),
    ("F", 12, 23.21),
    ("C", 12, 18.97),
    ("B", 2, 47.06),
    ("C", 2, 35.16),
]


@pytest.mark.parametrize(("drone", "load", "expected"), CHECKS)
def test_round_trip_distance_check_values(fleet, drone, load, expected):
    d = fleet.drones.loc[drone]
    got = round_trip_km(load, d["payload_lb"], d["speed_kmh"], d["flight_time_min"], 1.3)
    assert round(float(got), 2) == expected


def test_mfd_is_d_of_zero(fleet):
    b = fleet.drones.loc["B"]
    assert round(float(max_flight_distance_km(b["speed_kmh"], b["flight_time_min"])), 2) == 52.67
    assert float(round_trip_km(0, b["payload_lb"], b["speed_kmh"], b["flight_time_min"], 1.3)) == (
        pytest.approx(52.6667, abs=1e-4)
    )


def test_compute_ranges_table(fleet, destinations):
    ranges = compute_ranges(destinations, fleet, 1.3).set_index(["destination", "drone"])
    prch_f = ranges.loc[("PRCH", "F")]
    assert prch_f["load_lb"] == 12 and round(prch_f["reach_round_trip_km"], 1) == 11.6
    assert round(prch_f["reach_paper_km"], 2) == 23.21
    assert not ranges.loc[("PRCH", "B"), "within_payload"]  # 12 lb > 8 lb
    assert pd.isna(ranges.loc[("PRCH", "B"), "D_km"])


def test_default_tables_hold_the_problem_data(fleet):
    assert fleet.drones.loc["F", ["payload_lb", "speed_kmh", "flight_time_min"]].tolist() == [
        22,
        79,
        24,
    ]
    assert not fleet.drones.loc["F", "video"] and fleet.drones.loc["H", "tethered"]
    assert fleet.bays.loc["2", ["length_in", "width_in", "height_in"]].tolist() == [24, 20, 20]
    assert fleet.packages.loc["MED3", "weight_lb"] == 3
    assert [fleet.container[c] for c in ("length_in", "width_in", "height_in")] == [231, 92, 94]


def copy_tables(root, tmp_path):
    for name in ("drones", "bays", "packages", "container"):
        (tmp_path / f"{name}.csv").write_text((root / "config/fleet" / f"{name}.csv").read_text())
    return [tmp_path / f"{n}.csv" for n in ("drones", "bays", "packages", "container")]


@pytest.mark.parametrize(
    ("table", "old", "new", "message"),
    [
        ("drones", "B,30,30,22", "B,-30,30,22", r"drones\.csv, line 3, column length_in: '-30'"),
        (
            "drones",
            "C,60,50,30,14,64,35,yes,yes,2",
            "C,60,50,30,14,64,35,yes,yes,7",
            r"drones\.csv, line 4, column bay: unknown bay type '7'",
        ),
        ("packages", "package,length_in", "package,len_in", r"missing column\(s\) \['length_in'\]"),
        (
            "drones",
            "F,40,40,25,22,79,24,no",
            "F,40,40,25,22,79,,no",
            r"line 7, column flight_time_min: value missing",
        ),
        ("bays", "1,8,10,14", "1,8,0,14", r"bays\.csv, line 2, column width_in: '0'"),
    ],
)
def test_bad_tables_name_file_row_and_column(root, tmp_path, table, old, new, message):
    paths = copy_tables(root, tmp_path)
    path = tmp_path / f"{table}.csv"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))
    with pytest.raises(InputDataError, match=message):
        read_fleet(*paths)


# ---------------------------------------------------------------------------- fleet per base


@pytest.fixture(scope="module")
def plans(fleet, destinations):
    return cargo_bay_plans(destinations, fleet, compute_ranges(destinations, fleet, 1.3))[0]


def test_delivery_drone_has_the_best_worst_case_margin(plans):
    # HIMA 12.9 km, HPS 14.5 km, PRCH 11.3 km: only F reaches all three on a round trip.
    dist = {"HIMA": 12.9, "HPS": 14.5, "PRCH": 11.3}
    choice = delivery_choice(list(dist), dist, plans, "round_trip")
    assert choice.drone == "F" and choice.complete and choice.reaches_all
    assert choice.worst_margin_km == pytest.approx(29.22 / 2 - 14.5, abs=0.01)  # HPS
    # The margins are F's at every destination, not the best drone's (B's at HPS: 5.56).
    assert choice.margins_km["HPS"] == pytest.approx(29.2241 / 2 - 14.5, abs=1e-4)
    assert choice.margins_km["PRCH"] == pytest.approx(23.2106 / 2 - 11.3, abs=1e-4)
    one = delivery_choice(["HPA"], {"HPA": 10.0}, plans, "round_trip")
    assert one.drone == "B" and one.worst_margin_km == pytest.approx(23.53 - 10, abs=0.01)


def test_delivery_drone_with_a_negative_worst_margin_is_still_one_type(plans):
    # CMC 35.7 km and PRCH 19.6 km under the paper model: C (31.39, 18.97) has plans for both
    # and the best worst margin; B reaches CMC alone but has no plan for PRCH.
    dist = {"CMC": 35.73, "PRCH": 19.62}
    choice = delivery_choice(list(dist), dist, plans, "paper")
    assert choice.drone == "C" and choice.complete and not choice.reaches_all
    assert choice.unreached == pytest.approx(
        {"CMC": 35.73 - 31.3885, "PRCH": 19.62 - 18.9727}, abs=1e-3
    )
    assert drone_margins("F", list(dist), dist, plans, "paper").worst_margin_km == (
        pytest.approx(28.5732 - 35.73, abs=1e-3)
    )


def test_without_a_type_for_every_destination_one_type_is_chosen_deterministically():
    plans = pd.DataFrame(
        {
            "destination": ["A", "A", "B", "C", "C"],
            "drone": ["X", "Y", "Y", "X", "Z"],
            "feasible": [True, True, True, True, True],
            "D_km": [40.0, 30.0, 30.0, 40.0, 100.0],
        }
    )
    dist = {"A": 10.0, "B": 10.0, "C": 10.0}
    # X reaches A and C, Y reaches A and B (margins 10, 5 vs 5, 5): same count, X's worst
    # margin is better; Z reaches only C. B has no plan of X.
    choice = delivery_choice(list(dist), dist, plans, "round_trip")
    assert choice.drone == "X" and not choice.complete and not choice.reaches_all
    assert choice.margins_km == pytest.approx(
        {"A": 10.0, "B": float("nan"), "C": 10.0}, nan_ok=True
    )
    assert list(choice.unreached) == ["B"] and np.isnan(choice.unreached["B"])
    # A destination no drone can carry does not stop a type from being complete.
    none = pd.concat(
        [
            plans,
            pd.DataFrame(
                {"destination": ["D"], "drone": ["X"], "feasible": [False], "D_km": [np.nan]}
            ),
        ]
    )
    served = delivery_choice(["A", "C", "D"], {"A": 10.0, "C": 10.0, "D": 1.0}, none, "round_trip")
    assert served.drone == "X"
    assert served.complete and list(served.unreached) == ["D"]
    assert delivery_choice(["D"], {"D": 1.0}, none, "round_trip").drone is None


def test_select_fleet_counts(plans, fleet):
    assignment = pd.DataFrame(
        {"destination": ["HPA", "HIMA", "PRCH"], "base": [1, 2, 2], "distance_km": [10.0, 5.0, 5.0]}
    )
    bases = pd.DataFrame({"base": [1, 2]})
    table = select_fleet(assignment, bases, plans, fleet, "round_trip", 2, 2)
    counts = {(r.base, r.drone): (r.role, r.count) for r in table.itertuples()}
    assert counts[(1, "B")] == ("delivery+reconnaissance", 4)  # the paper's B x 4
    assert counts[(1, "H")] == ("tethered", 2)
    assert counts[(2, "F")] == ("delivery", 2)  # F serves HIMA and PRCH with the best margin
    assert counts[(2, "B")] == ("reconnaissance", 2)
    assert reconnaissance_drone(fleet) == "B"
    # one flies per role, the others are spares; every tethered drone flies
    flying = {(r.base, r.drone): r.flying for r in table.itertuples()}
    assert flying == {(1, "B"): 2, (1, "H"): 2, (2, "F"): 1, (2, "B"): 1, (2, "H"): 2}


def test_delivery_drone_falling_short_is_visible_in_the_fleet_table(plans, fleet):
    # One base serving CMC at 35.73 km and PRCH at 19.62 km under the paper model: its
    # delivery drone C misses CMC by 4.34 km and PRCH by 0.65 km.
    assignment = pd.DataFrame(
        {
            "destination": ["CMC", "PRCH", "HPA"],
            "base": [1, 1, 2],
            "distance_km": [35.73, 19.62, 40.0],
        }
    )
    bases = pd.DataFrame({"base": [1, 2]})
    table = select_fleet(assignment, bases, plans, fleet, "paper", 2, 2)
    delivery = table[table["role"].str.contains("delivery")].set_index("base")
    assert delivery.loc[1, "drone"] == "C" and not delivery.loc[1, "reaches_all"]
    assert delivery.loc[1, "shortfall_km"] == pytest.approx(35.73 - 31.3885, abs=1e-3)
    assert delivery.loc[1, "unreached"] == "CMC:4.34;PRCH:0.65"
    assert delivery.loc[2, "drone"] == "B" and delivery.loc[2, "reaches_all"]
    assert delivery.loc[2, "shortfall_km"] == 0 and not delivery.loc[2, "tight"]  # 7.06 km
    warnings = fleet_warnings(table, "paper")
    assert any(
        w.startswith("base 1: delivery drone C does not reach CMC:4.34;PRCH:0.65")
        and "4.34 km" in w
        for w in warnings
    )


def test_select_fleet_takes_the_delivery_drone_of_the_bases_stage(plans, fleet):
    assignment = pd.DataFrame(
        {"destination": ["HIMA", "PRCH"], "base": [1, 1], "distance_km": [11.0, 11.0]}
    )
    decided = select_fleet(
        assignment, pd.DataFrame({"base": [1]}), plans, fleet, "round_trip", 2, 0
    )
    assert decided.loc[decided["role"] == "delivery", "drone"].tolist() == ["F"]
    recorded = pd.DataFrame({"base": [1], "delivery_drone": ["C"]})
    table = select_fleet(
        assignment, recorded, plans, fleet, "round_trip", 2, 0, tight_margin_km=1.0
    )
    row = table[table["role"] == "delivery"].iloc[0]
    assert row["drone"] == "C" and not row["reaches_all"]  # C reaches PRCH only to 9.49 km
    assert row["unreached"] == "PRCH:1.51" and row["shortfall_km"] == pytest.approx(
        1.5137, abs=1e-3
    )
    f = select_fleet(
        assignment, recorded.assign(delivery_drone="F"), plans, fleet, "round_trip", 2, 0
    ).iloc[0]
    assert f["reaches_all"] and f["tight"]  # F: PRCH 11.61 - 11 = 0.61 km < 1 km
    with pytest.raises(InputDataError, match=r"base 1: delivery drone 'Q'"):
        select_fleet(
            assignment, recorded.assign(delivery_drone="Q"), plans, fleet, "round_trip", 2, 0
        )


def test_transfers_use_the_one_way_range(fleet):
    bases = pd.DataFrame({"base": [1, 2]})
    table = pd.DataFrame({"base": [1, 2], "drone": ["B", "B"]})
    pairs = pd.DataFrame({"from_base": [1, 2], "to_base": [2, 1], "distance_km": [41.5, 45.0]})
    out = medicine_transfers(bases, table, fleet, 1.3, pairs).set_index(["from_base", "package"])
    # B with one MED1 (2 lb): 79 km/h * 40 min * (1 - 2 / 10.4) / 60 = 42.54 km.
    assert out.loc[(1, "MED1"), "range_km"] == pytest.approx(42.54, abs=0.01)
    assert out.loc[(1, "MED1"), "feasible"] and not out.loc[(2, "MED1"), "feasible"]
