"""Base placement on the real Puerto Rico field and on small synthetic fields, and its failure
modes."""

from __future__ import annotations

import geopandas as gpd
import numpy as np
import pandas as pd
import pytest
from affine import Affine
from pyproj import Geod, Transformer

from dronego.data.destinations import locate_destinations
from dronego.data.field import Field, close_no_fly, write_field
from dronego.data.grid import Grid
from dronego.errors import ConfigError
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.base_tables import base_distances, bases_table, layouts_table
from dronego.fleet.bases import (
    BaseLayout,
    best_layout,
    choose_bases,
    geodesic_km,
    layout_for_k,
    road_cells,
    unreachable_text,
)
from dronego.fleet.cargo import cargo_bay_plans
from dronego.fleet.ranges import compute_ranges, reach_radius_km
from dronego.fleet.run import BasesOutputs, run_bases

from helpers import ALBERS

SETTINGS = {
    "k_max": 3,
    "road_points": 1500,
    "destination_weight": 1.0,
    "weight_growth": 2.0,
    "max_reweights": 6,
    "seed": 2019,
    "n_init": 4,
}


@pytest.fixture(scope="module")
def located(pr_field, destinations):
    field, _ = pr_field
    return locate_destinations(destinations, field.grid, field.land)


def choose(field, destinations, plans, range_model, **settings):
    """:func:`choose_bases` with the settings ``range_model`` and ``settings``."""
    return choose_bases(
        field=field,
        destinations=destinations,
        plans=plans,
        settings=BaseSettings(range_model=range_model, **settings),
    )


def plans_for(dests, fleet):
    return cargo_bay_plans(dests, fleet, compute_ranges(dests, fleet, 1.3))[0]


@pytest.mark.parametrize("model", ["round_trip", "paper"])
def test_bases_reach_every_destination(pr_field, located, fleet, model):
    field, _ = pr_field
    plans = plans_for(located, fleet)
    chosen, layouts, sample = choose(field, located, plans, model, **SETTINGS)
    assert chosen.unreachable == []
    assert [lay.k for lay in layouts] == list(range(1, chosen.k + 1))
    assert len(sample) == 1500
    bases = chosen.bases
    assert (field.land[bases["row"], bases["col"]] == 1).all()
    assert (field.importance[bases["row"], bases["col"]] > 0).all()  # on a road cell
    a = chosen.assignment.merge(bases, on="base").merge(
        located, left_on="destination", right_on="id", suffixes=("_b", "")
    )
    dist = geodesic_km(a["lon_b"], a["lat_b"], a["lon"], a["lat"])
    assert np.allclose(dist, a["distance_km"])
    assert (a[f"margin_{model}_km"] >= 0).all() and a["status"].str.startswith("reachable").all()
    assert sorted(chosen.assignment["destination"]) == sorted(located["id"])
    check_delivery_margins(chosen, plans)
    # One delivery drone per base, the same in both tables.
    drones = chosen.assignment.set_index("destination")
    assert drones.groupby("base")["delivery_drone"].nunique().eq(1).all()
    assert (
        drones["delivery_drone"]
        .eq(drones["base"].map(bases.set_index("base")["delivery_drone"]))
        .all()
    )
    if model == "round_trip":
        # PRCH's best plan (F, 12 lb) reaches 11.6 km: one drone type must reach the whole base.
        prch = chosen.assignment.set_index("destination").loc["PRCH"]
        assert prch["distance_km"] <= 11.61
    assert base_distances(bases)["distance_km"].gt(0).all() or chosen.k == 1


def test_layout_for_k_is_the_layout_the_search_places(pr_field, located, fleet):
    """The trade-offs' k comparison places k bases by layout_for_k: the layout of every k the
    search tried, and one more k beyond it."""
    field, _ = pr_field
    plans = plans_for(located, fleet)
    settings = BaseSettings(range_model="round_trip", **SETTINGS)
    _, layouts, _ = choose_bases(field=field, destinations=located, plans=plans, settings=settings)
    for tried in layouts:
        again = layout_for_k(
            tried.k, field=field, destinations=located, plans=plans, settings=settings
        )
        pd.testing.assert_frame_equal(again.bases, tried.bases)
        pd.testing.assert_frame_equal(again.assignment, tried.assignment)
    beyond = layout_for_k(
        layouts[-1].k + 1, field=field, destinations=located, plans=plans, settings=settings
    )
    assert len(beyond.bases) == layouts[-1].k + 1


def check_delivery_margins(layout, plans, tight_margin_km=1.0):
    """Every destination's margins (both models), reach and tight flag are those of its base's
    delivery drone's plan."""
    radius = plans[plans["feasible"]].set_index(["destination", "drone"])["D_km"]
    for r in layout.assignment.itertuples():
        for model in ("round_trip", "paper"):
            own = float(reach_radius_km(radius[(r.destination, r.delivery_drone)], model))
            assert getattr(r, f"margin_{model}_km") == pytest.approx(own - r.distance_km)
            assert getattr(r, f"reachable_{model}") == (own >= r.distance_km)
        margin = getattr(r, f"margin_{layout.range_model}_km")
        assert r.tight == (0 <= margin < tight_margin_km)
        assert r.status.startswith("reachable (tight") == r.tight


def test_paper_model_two_bases_leave_a_destination_to_a_drone_that_misses_it(
    pr_field, located, fleet
):
    """Under the paper model two bases are not enough once each base's one delivery drone
    judges its reach (no drone type has plans reaching both CMC and PRCH from one base)."""
    field, _ = pr_field
    plans = plans_for(located, fleet)
    chosen, layouts, _ = choose(field, located, plans, "paper", **SETTINGS)
    assert chosen.k == 3 and chosen.unreachable == []
    two = layouts[1]
    assert two.k == 2 and "CMC" in two.unreachable
    cmc = two.assignment.set_index("destination").loc["CMC"]
    assert cmc["status"].startswith("out of reach by") and cmc["shortfall_km"] > 0
    check_delivery_margins(two, plans)
    by_k = layouts_table(layouts, chosen)
    assert by_k["n_unreachable"].tolist()[1] == len(two.unreachable) and by_k["chosen"].sum() == 1


def test_paper_model_needs_no_more_bases_than_round_trip(pr_field, located, fleet):
    field, _ = pr_field
    plans = plans_for(located, fleet)
    ks = {
        model: choose(field, located, plans, model, **SETTINGS)[0].k
        for model in ("round_trip", "paper")
    }
    assert ks["paper"] <= ks["round_trip"]


def test_unservable_destination_is_reported_and_the_run_goes_on(pr_field, located, fleet):
    field, _ = pr_field
    heavy = located.copy()
    heavy.loc[heavy["id"] == "HPA", "MED3"] = 10  # 32 lb: no drone can carry it
    plans = plans_for(heavy, fleet)
    assert not plans[plans["destination"] == "HPA"]["feasible"].any()
    chosen, layouts, _ = choose(
        field, heavy, plans, "round_trip", **{**SETTINGS, "max_reweights": 2}
    )
    # Every k leaves HPA out: the fewest unreachable, then the smallest shortfall, then the
    # smallest k wins.
    assert chosen.unreachable == ["HPA"] and chosen.k == min(
        lay.k for lay in layouts if lay.unreachable == ["HPA"]
    )
    row = chosen.assignment.set_index("destination").loc["HPA"]
    assert row["status"] == "no drone can carry its daily demand"
    assert not row["reachable_round_trip"] and np.isnan(row["shortfall_km"])


def test_k_max_above_destinations_is_a_config_error(pr_field, located, fleet):
    field, _ = pr_field
    two = located.iloc[:2]
    with pytest.raises(ConfigError, match=r"bases\.k_max: 3 bases for 2 destination"):
        choose(field, two, plans_for(two, fleet), "round_trip", **SETTINGS)


def test_road_cells_are_land_cells_with_importance(pr_field):
    field, _ = pr_field
    cells = road_cells(field)
    assert len(cells) == int(((field.importance > 0) & (field.land == 1)).sum())
    assert pd.Series(cells["lat"]).between(17.8, 18.6).all()


# ---------------------------------------------------------------------- synthetic fields

KM = 1000.0
TOP = 380 * KM  # grid top edge (m, Albers): around 18.4 N, like Puerto Rico


def synthetic_field(width_km: int, height_km: int, road_cols=None) -> Field:
    """An all-land field of 1 km cells; road cells everywhere or only in ``road_cols``."""
    grid = Grid(ALBERS, Affine(KM, 0, 0, 0, -KM, TOP), width_km, height_km)
    importance = np.zeros(grid.shape, np.float32)
    if road_cols is None:
        importance[:] = 1
    else:
        importance[:, road_cols] = 1
    ones = np.ones(grid.shape, np.uint8)
    return Field(grid, np.zeros(grid.shape, np.float32), importance, ones, ones)


def synthetic_destinations(field: Field, points: dict[str, tuple[float, float]]) -> pd.DataFrame:
    """Destinations at (x, y) km of the field's grid CRS, with lon and lat."""
    ids = list(points)
    x = np.array([points[d][0] for d in ids]) * KM
    y = TOP - np.array([points[d][1] for d in ids]) * KM
    lon, lat = Transformer.from_crs(ALBERS, "EPSG:4326", always_xy=True).transform(x, y)
    return pd.DataFrame({"id": ids, "x": x, "y": y, "lon": lon, "lat": lat})


def synthetic_plans(
    radii_km: dict[tuple[str, str], float], model: str, infeasible=()
) -> pd.DataFrame:
    """Feasible plans whose reach radius under ``model`` is ``radii_km[(destination, drone)]``
    (D = 2 r on a round trip, r under the paper model), and infeasible (destination, drone)."""
    factor = 2.0 if model == "round_trip" else 1.0
    rows = [
        {"destination": d, "drone": drone, "feasible": True, "D_km": r * factor}
        for (d, drone), r in radii_km.items()
    ]
    rows += [
        {"destination": d, "drone": drone, "feasible": False, "D_km": np.nan}
        for d, drone in infeasible
    ]
    return pd.DataFrame(rows)


SYNTH = {
    "road_points": 5000,
    "destination_weight": 1.0,
    "weight_growth": 2.0,
    "max_reweights": 2,
    "seed": 1,
    "n_init": 2,
}
# A and B are 40 km apart. Drone X reaches 100 km at A but has no plan for B; drone Y has
# plans for both but reaches only 5 km at A and 30 km at B: from no cell does one type
# reach both, though "some drone" reaches each from the middle.
RADII = {("A", "X"): 100.0, ("A", "Y"): 5.0, ("B", "Y"): 30.0}


@pytest.mark.parametrize("model", ["round_trip", "paper"])
def test_reach_is_judged_by_the_base_delivery_drone(model):
    field = synthetic_field(60, 20)
    dests = synthetic_destinations(field, {"A": (10.5, 10.5), "B": (50.5, 10.5)})
    plans = synthetic_plans(RADII, model)
    one, layouts, _ = choose(field, dests, plans, model, k_max=1, **SYNTH)
    # One base: its delivery drone is Y (the only type with plans for both), which misses A.
    assert one.k == 1 and one.unreachable == ["A"]
    # The reweighting trigger (docs/model.md section 5): from the centroid some plan reaches
    # each destination
    # (X reaches A), so the weights stay; the base's delivery drone Y still misses A.
    assert one.rounds == 0
    rows = one.assignment.set_index("destination")
    assert (rows["delivery_drone"] == "Y").all()
    a = rows.loc["A"]
    other = "paper" if model == "round_trip" else "round_trip"
    assert a[f"margin_{model}_km"] == pytest.approx(5.0 - a["distance_km"])
    assert a[f"margin_{other}_km"] == pytest.approx(
        float(reach_radius_km(plans.loc[1, "D_km"], other)) - a["distance_km"]
    )
    assert not a[f"reachable_{model}"] and a["shortfall_km"] == pytest.approx(a["distance_km"] - 5)
    assert a["status"] == f"out of reach by {a['shortfall_km']:.2f} km with drone Y ({model})"
    assert a["drones_" + model] == "X"  # X would reach it, but the base does not carry X
    assert rows.loc["B", "status"] == "reachable" and rows.loc["B", "shortfall_km"] == 0
    table = bases_table(one)
    assert table.loc[0, "delivery_drone"] == "Y"
    assert table.loc[0, "unreachable_destinations"] == "A"
    assert table.loc[0, "worst_margin_km"] == pytest.approx(a[f"margin_{model}_km"])
    by_k = layouts_table(layouts, one)
    assert by_k.loc[0, "n_unreachable"] == 1
    assert by_k.loc[0, "shortfall_km"] == pytest.approx(a["shortfall_km"])
    assert by_k.loc[0, "shortfalls"] == f"A:{a['shortfall_km']:.2f}"
    assert unreachable_text(one).startswith("A (base 1): out of reach by")
    # Two bases reach both, each with its own delivery drone.
    two, layouts, _ = choose(field, dests, plans, model, k_max=2, **SYNTH)
    assert two.k == 2 and two.unreachable == [] and [lay.k for lay in layouts] == [1, 2]
    drones = two.assignment.set_index("destination")["delivery_drone"]
    assert drones["A"] == "X" and drones["B"] == "Y"
    assert layouts_table(layouts, two)["chosen"].tolist() == [False, True]


def test_k_with_fewest_unreachable_then_least_shortfall_then_smallest_k():
    # T has no feasible plan: every k leaves it out. k = 1 also misses A (as above); k = 2
    # and k = 3 miss only T, with no finite shortfall: the smaller k wins, not k_max.
    field = synthetic_field(60, 20)
    dests = synthetic_destinations(field, {"A": (10.5, 10.5), "B": (50.5, 10.5), "T": (55.5, 15.5)})
    plans = synthetic_plans(RADII, "round_trip", infeasible=[("T", "X"), ("T", "Y")])
    chosen, layouts, _ = choose(field, dests, plans, "round_trip", k_max=3, **SYNTH)
    assert [lay.k for lay in layouts] == [1, 2, 3]
    assert [sorted(lay.unreachable) for lay in layouts] == [["A", "T"], ["T"], ["T"]]
    assert chosen.k == 2
    by_k = layouts_table(layouts, chosen)
    assert by_k["n_unreachable"].tolist() == [2, 1, 1]
    assert by_k.loc[0, "shortfall_km"] > 0 and by_k.loc[1:, "shortfall_km"].eq(0).all()
    assert by_k.loc[1, "shortfalls"] == "T:no plan"
    t = chosen.assignment.set_index("destination").loc["T"]
    assert t["status"] == "no drone can carry its daily demand" and np.isnan(t["shortfall_km"])


def test_run_bases_writes_tables_and_layers_that_agree(tmp_path, caplog):
    """The entry point of rule cluster_bases, with explicit paths, on the case above: its
    files are read back and checked against one another and against the plans' radii."""
    field = synthetic_field(60, 20)
    dests = synthetic_destinations(field, {"A": (10.5, 10.5), "B": (50.5, 10.5), "T": (55.5, 15.5)})
    write_field(field, tmp_path / "field.tif")
    dests.assign(name=dests["id"], MED1=1, MED2=0, MED3=0)[
        ["id", "name", "lat", "lon", "MED1", "MED2", "MED3"]
    ].to_csv(tmp_path / "destinations.csv", index=False)
    synthetic_plans(RADII, "round_trip", infeasible=[("T", "X"), ("T", "Y")]).to_csv(
        tmp_path / "plans.csv", index=False
    )
    outputs = BasesOutputs.in_folder(tmp_path / "bases")
    with caplog.at_level("WARNING", logger="dronego.fleet.run"):
        run_bases(
            tmp_path / "field.tif",
            tmp_path / "destinations.csv",
            tmp_path / "plans.csv",
            BaseSettings(range_model="round_trip", k_max=3, **SYNTH),
            outputs,
        )
    bases = pd.read_csv(outputs.bases)
    assignment = pd.read_csv(outputs.assignment)
    by_k = pd.read_csv(outputs.by_k)
    # Two bases (k = 3 leaves out T as k = 2 does), every destination assigned to one of them.
    assert bases["k"].tolist() == [2, 2] and bases["base"].is_unique
    assert sorted(assignment["destination"]) == ["A", "B", "T"]
    assert assignment["base"].isin(bases["base"]).all()
    assert by_k["k"].tolist() == [1, 2, 3] and by_k["chosen"].tolist() == [False, True, False]
    # A and B are within their delivery drone's radius of their base (geodesic, WGS84).
    rows = assignment.set_index("destination")
    base_at = bases.set_index("base").loc[rows["base"], ["lon", "lat"]].to_numpy()
    dest_at = dests.set_index("id").loc[rows.index, ["lon", "lat"]].to_numpy()
    _, _, metres = Geod(ellps="WGS84").inv(*base_at.T, *dest_at.T)
    km = pd.Series(metres / 1000, index=rows.index)
    assert np.allclose(km, rows["distance_km"], atol=0.02)
    for d in ("A", "B"):
        assert km[d] <= RADII[(d, rows.loc[d, "delivery_drone"])]
        assert rows.loc[d, "status"] == "reachable"
    assert rows.loc["T", "status"] == "no drone can carry its daily demand"
    warned = [r.getMessage() for r in caplog.records]
    assert len(warned) == 1 and warned[0].startswith("k=2 leaves 1 destination(s) out of reach")
    assert "T (base " in warned[0]
    # The GeoPackage: both layers in EPSG:4326, as many points as the CSVs' rows, where they say.
    assert [name for name, _ in gpd.list_layers(outputs.gpkg).values] == ["bases", "destinations"]
    points = gpd.read_file(outputs.gpkg, layer="bases")
    dest_points = gpd.read_file(outputs.gpkg, layer="destinations")
    assert points.crs.to_epsg() == 4326 and dest_points.crs.to_epsg() == 4326
    assert len(points) == len(bases) and len(dest_points) == len(assignment)
    assert np.allclose(points.geometry.x, bases["lon"], atol=1e-4)
    assert np.allclose(points.geometry.y, bases["lat"], atol=1e-4)
    assert dest_points.set_index("id")["base"].to_dict() == rows["base"].to_dict()


def layout(k: int, shortfalls: dict[str, float]) -> BaseLayout:
    assignment = pd.DataFrame(
        {"destination": list(shortfalls), "shortfall_km": list(shortfalls.values())}
    )
    return BaseLayout(
        k=k,
        bases=pd.DataFrame(),
        assignment=assignment,
        rounds=0,
        destination_weight=1.0,
        unreachable=[d for d, s in shortfalls.items() if not s == 0],
    )


def test_best_layout_order():
    reach = layout(3, {"A": 0.0, "B": 0.0})
    assert best_layout([layout(1, {"A": 2.0, "B": 0.0}), layout(2, {"A": 0, "B": 0}), reach]).k == 2
    one_far = layout(1, {"A": 9.0, "B": 0.0})
    two_near = layout(2, {"A": 0.0, "B": 1.0})
    three_both = layout(3, {"A": 0.5, "B": 0.5})
    assert best_layout([one_far, two_near, three_both]).k == 2  # fewest, then least shortfall
    assert best_layout([layout(1, {"A": 1.0}), layout(2, {"A": 1.0})]).k == 1
    assert best_layout([layout(1, {"A": np.nan}), layout(2, {"A": 0.1})]).k == 1


@pytest.mark.parametrize(("threshold", "tight"), [(1.0, True), (0.2, False)])
def test_tight_margins_are_flagged(threshold, tight):
    # Roads only in column 5 (x = 5.5 km); the destination 11 km east of it; its one plan
    # reaches 11.5 km: the base reaches it with about 0.5 km to spare.
    field = synthetic_field(30, 21, road_cols=[5])
    dests = synthetic_destinations(field, {"P": (16.5, 10.5)})
    plans = synthetic_plans({("P", "F"): 11.5}, "round_trip")
    chosen, _, _ = choose(
        field, dests, plans, "round_trip", k_max=1, tight_margin_km=threshold, **SYNTH
    )
    row = chosen.assignment.iloc[0]
    margin = row["margin_round_trip_km"]
    assert 0.2 < margin < 1.0 and chosen.unreachable == []
    assert row["tight"] == tight
    assert row["status"] == (f"reachable (tight: {margin:.2f} km margin)" if tight else "reachable")
    assert bases_table(chosen).loc[0, "tight_destinations"] == ("P" if tight else "")


def test_reweighting_trigger_is_out_of_reach_of_the_centroid_for_every_plan():
    from dronego.fleet.bases import reach_table, short_of_centroids

    field = synthetic_field(60, 20)
    dests = synthetic_destinations(field, {"A": (10.5, 10.5), "B": (50.5, 10.5), "T": (55.5, 15.5)})
    plans = synthetic_plans(RADII, "paper", infeasible=[("T", "X"), ("T", "Y")])
    reach = reach_table(plans, "paper")
    lon, lat = dests["lon"].to_numpy(), dests["lat"].to_numpy()
    # One centroid on A: X reaches A (0 km), nothing reaches B (40 km > Y's 30 km), and T
    # has no plan at all (moving the centroid cannot help it).
    short = short_of_centroids(dests, np.zeros(3, int), lon[:1], lat[:1], reach)
    assert short.tolist() == [False, True, False]
    # A centroid on B: Y reaches B, X reaches A 40 km away.
    short = short_of_centroids(dests, np.zeros(3, int), lon[1:2], lat[1:2], reach)
    assert short.tolist() == [False, False, False]


def test_base_settings_are_read_from_the_config_keys():
    """Each setting comes from its own key (distinct values, so a swapped key shows), and a
    bad value is an error naming the key."""
    config = {
        "seed": 11,
        "fleet": {
            "range_model": "paper",
            "tight_margin_km": 0.4,
            "range_speed": "flown",
            "mdc_factor": 1.25,
        },
        "delivery": {"path": "flown", "split_loads": True, "reserve_share": 0.15},
        "missions": {
            "max_speed_ms": 18.0,
            "height_m": 60.0,
            "min_clearance_m": 25.0,
            "altitude_tolerance_m": 12.0,
        },
        "bases": {
            "k_max": 2,
            "road_points": 700,
            "destination_weight": 1.5,
            "weight_growth": 3.0,
            "max_reweights": 5,
            "kmeans_n_init": 4,
        },
    }
    assert BaseSettings.from_config(config) == BaseSettings(
        range_model="paper",
        k_max=2,
        road_points=700,
        destination_weight=1.5,
        weight_growth=3.0,
        max_reweights=5,
        seed=11,
        n_init=4,
        tight_margin_km=0.4,
        path="flown",
        split_loads=True,
        reserve_share=0.15,
        max_speed_ms=18.0,
        mdc_factor=1.25,
        height_m=60.0,
        min_clearance_m=25.0,
        altitude_tolerance_m=12.0,
    )
    catalogue = {**config, "fleet": {**config["fleet"], "range_speed": "catalogue"}}
    assert BaseSettings.from_config(catalogue).max_speed_ms is None
    bad = {**config, "delivery": {**config["delivery"], "reserve_share": 1.0}}
    with pytest.raises(ConfigError, match=r"config key delivery\.reserve_share"):
        BaseSettings.from_config(bad)
    bad = {**config, "bases": {**config["bases"], "weight_growth": 1.0}}
    with pytest.raises(ConfigError, match=r"config key bases\.weight_growth"):
        BaseSettings.from_config(bad)
    bad = {**config, "fleet": {**config["fleet"], "range_model": "straight"}}
    with pytest.raises(ConfigError, match=r"config key fleet\.range_model"):
        BaseSettings.from_config(bad)


def test_a_centroid_inside_a_no_fly_zone_snaps_to_the_nearest_allowed_road_cell():
    """Two destinations either side of a 5 x 5 km zone put the one base's centroid inside it:
    the base goes to the nearest road cell outside the zone, not into it."""
    field = synthetic_field(21, 21)
    zone = np.zeros(field.grid.shape, np.uint8)
    zone[8:13, 8:13] = 1
    field = close_no_fly(field, zone)
    dests = synthetic_destinations(field, {"A": (3.5, 10.5), "B": (17.5, 10.5)})
    plans = synthetic_plans({("A", "X"): 100.0, ("B", "X"): 100.0}, "round_trip")
    one, _, sample = choose(field, dests, plans, "round_trip", k_max=1, **SYNTH)
    assert not (field.no_fly[sample["row"], sample["col"]] == 1).any()
    (base,) = one.bases.itertuples()
    t = field.grid.transform
    centroid_col = int((base.centroid_x - t.c) // t.a)
    centroid_row = int((base.centroid_y - t.f) // t.e)
    assert field.no_fly[centroid_row, centroid_col] == 1  # the case: a centroid in the zone
    assert field.no_fly[base.row, base.col] == 0 and field.land[base.row, base.col] == 1
    # The nearest cell outside the zone, found here from the cell centres.
    rows, cols = np.nonzero(field.no_fly == 0)
    d2 = (t.c + (cols + 0.5) * t.a - base.centroid_x) ** 2 + (
        t.f + (rows + 0.5) * t.e - base.centroid_y
    ) ** 2
    assert base.snap_km == pytest.approx(np.sqrt(d2.min()) / 1000)
