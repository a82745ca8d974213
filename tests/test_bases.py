"""Base placement on the real Puerto Rico field and its failure modes."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from dronego.bases import base_distances, choose_bases, geodesic_km, road_cells
from dronego.cargo import cargo_bay_plans
from dronego.destinations import locate_destinations
from dronego.errors import ConfigError
from dronego.fleet import compute_ranges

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


def plans_for(dests, fleet):
    return cargo_bay_plans(dests, fleet, compute_ranges(dests, fleet, 1.3))[0]


@pytest.mark.parametrize("model", ["round_trip", "paper"])
def test_bases_reach_every_destination(pr_field, located, fleet, model):
    field, _ = pr_field
    plans = plans_for(located, fleet)
    chosen, layouts, sample = choose_bases(
        field=field, destinations=located, plans=plans, range_model=model, **SETTINGS
    )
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
    assert (a[f"margin_{model}_km"] >= 0).all() and (a["status"] == "reachable").all()
    assert sorted(chosen.assignment["destination"]) == sorted(located["id"])
    if model == "round_trip":
        # PRCH's best plan (F, 12 lb) reaches 11.6 km: one drone type must reach the whole base.
        prch = chosen.assignment.set_index("destination").loc["PRCH"]
        assert prch["distance_km"] <= 11.61
    assert base_distances(bases)["distance_km"].gt(0).all() or chosen.k == 1


def test_paper_model_needs_no_more_bases_than_round_trip(pr_field, located, fleet):
    field, _ = pr_field
    plans = plans_for(located, fleet)
    ks = {
        model: choose_bases(
            field=field, destinations=located, plans=plans, range_model=model, **SETTINGS
        )[0].k
        for model in ("round_trip", "paper")
    }
    assert ks["paper"] <= ks["round_trip"]


def test_unservable_destination_is_reported_and_the_run_goes_on(pr_field, located, fleet):
    field, _ = pr_field
    heavy = located.copy()
    heavy.loc[heavy["id"] == "HPA", "MED3"] = 10  # 32 lb: no drone can carry it
    plans = plans_for(heavy, fleet)
    assert not plans[plans["destination"] == "HPA"]["feasible"].any()
    chosen, _, _ = choose_bases(
        field=field,
        destinations=heavy,
        plans=plans,
        range_model="round_trip",
        **{**SETTINGS, "max_reweights": 2},
    )
    assert chosen.k == 3 and chosen.unreachable == ["HPA"]
    row = chosen.assignment.set_index("destination").loc["HPA"]
    assert row["status"] == "no drone can carry its daily demand"
    assert not row["reachable_round_trip"]


def test_k_max_above_destinations_is_a_config_error(pr_field, located, fleet):
    field, _ = pr_field
    two = located.iloc[:2]
    with pytest.raises(ConfigError, match=r"bases\.k_max: 3 bases for 2 destination"):
        choose_bases(
            field=field,
            destinations=two,
            plans=plans_for(two, fleet),
            range_model="round_trip",
            **SETTINGS,
        )


def test_road_cells_are_land_cells_with_importance(pr_field):
    field, _ = pr_field
    cells = road_cells(field)
    assert len(cells) == int(((field.importance > 0) & (field.land == 1)).sum())
    assert pd.Series(cells["lat"]).between(17.8, 18.6).all()
