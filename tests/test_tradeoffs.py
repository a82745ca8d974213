"""The trade-offs (docs/model.md section 14): container mixes, the recommendation, the
settings' checks and the reconnaissance drones a mix flies."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from dronego.delivery.run import flying_delivery_drones
from dronego.errors import ConfigError, InputDataError
from dronego.fleet.container import pack_base_containers
from dronego.fleet.reconnaissance import base_drones
from dronego.fleet.tables import SIZE
from dronego.tradeoff.mixes import container_mixes, mix_fleet
from dronego.tradeoff.recommend import choose_mix, mark_recommended, recommend
from dronego.tradeoff.settings import TradeoffSettings, check_tradeoff

from validators import check_placements

B_BOX, H_BOX = (30, 30, 22), (65, 75, 41)


def paper_table() -> pd.DataFrame:
    """The paper's fleet of two bases, as select_fleet writes it: 4 B for both roles (2
    fly) and 2 tethered H at each."""
    rows = []
    for base in (1, 2):
        rows.append(
            {"base": base, "drone": "B", "role": "delivery+reconnaissance", "count": 4, "flying": 2}
        )
        rows.append({"base": base, "drone": "H", "role": "tethered", "count": 2, "flying": 2})
    table = pd.DataFrame(rows)
    for c, b, h in zip(SIZE, B_BOX, H_BOX, strict=True):
        table[c] = np.where(table["drone"] == "B", b, h).astype(float)
    return table


ASSIGNMENT = pd.DataFrame({"destination": ["HPA", "HIMA", "HPS", "PRCH"], "base": [1, 2, 2, 2]})


def test_mixes_are_valid_packings_with_their_supporting_days(fleet, destinations):
    settings = TradeoffSettings(min_supporting_days=300, step_drones=2, max_drones=6)
    mixes, items = container_mixes(paper_table(), ASSIGNMENT, destinations, fleet, settings, 2)
    box = fleet.container
    size = tuple(int(box[c]) for c in SIZE)
    door = sorted((int(box["door_width_in"]), int(box["door_height_in"])))
    demand = destinations.set_index("id")[["MED1", "MED2", "MED3"]]
    for r in mixes.itertuples():
        mine = items[(items["base"] == r.base) & (items["mix"] == r.mix)]
        check_placements(
            size, mine[["name", "x", "y", "z", "dx", "dy", "dz"]].itertuples(index=False)
        )
        for edges in mine[["dx", "dy", "dz"]].itertuples(index=False):
            small = sorted(edges)[:2]
            assert small[0] <= door[0] and small[1] <= door[1], "a box does not pass the door"
        counts = mine[mine["kind"] == "package"]["name"].value_counts()
        per_day = demand.loc[ASSIGNMENT.loc[ASSIGNMENT["base"] == r.base, "destination"]].sum()
        days = min(counts.get(n, 0) / d for n, d in per_day.items() if d > 0)
        assert r.supporting_days == math.floor(days)
        drones = mine[mine["kind"] == "drone"]["name"].value_counts()
        assert r.drone_B == drones["B"] == 4 + 2 * r.extra_drones  # spares shipped too
        assert r.flying_reconnaissance == 2 + r.extra_drones
        assert r.fill_ratio == pytest.approx(
            float((mine["dx"] * mine["dy"] * mine["dz"]).sum()) / math.prod(size), abs=1e-4
        )
    for _, own in mixes.groupby("base"):
        assert list(own["extra_drones"]) == list(range(0, 2 * len(own), 2))  # steps of 2
        assert own["flying_reconnaissance"].max() <= 6
        assert (own.loc[~own["paper"], "supporting_days"] >= 300).all()


def test_the_papers_fill_is_mix_0_and_equals_the_containers(fleet, destinations):
    settings = TradeoffSettings(min_supporting_days=30, step_drones=2, max_drones=4)
    table = paper_table()
    mixes, _ = container_mixes(table, ASSIGNMENT, destinations, fleet, settings, 2)
    today, _, _ = pack_base_containers(table, ASSIGNMENT, destinations, fleet)
    paper = mixes[mixes["paper"]].set_index("base")
    assert list(paper["mix"]) == [0, 0]
    for column in ("MED1", "MED2", "MED3", "drone_B", "drone_H", "fill_ratio", "supporting_days"):
        assert paper[column].tolist() == today.set_index("base")[column].tolist(), column


def test_the_sweep_ends_at_the_stock_floor(fleet, destinations):
    settings = TradeoffSettings(min_supporting_days=340, step_drones=2, max_drones=None)
    mixes, _ = container_mixes(paper_table(), ASSIGNMENT, destinations, fleet, settings, 2)
    own = mixes[mixes["base"] == 2]
    assert (own["supporting_days"] >= 340).all()
    # the next step, packed here, falls below the floor
    extra = int(own["extra_drones"].max()) + 2
    nxt = mix_fleet(paper_table(), {2: extra}, fleet, 2)
    summary, _, _ = pack_base_containers(
        nxt[nxt["base"] == 2], ASSIGNMENT[ASSIGNMENT["base"] == 2], destinations, fleet
    )
    assert summary["supporting_days"].iloc[0] < 340


def test_an_extra_drone_row_flies_the_campaign_not_the_deliveries():
    table = mix_fleet_table()
    assert base_drones(table, 1) == 2 + 4
    assert base_drones(table, 2) == 2
    assert flying_delivery_drones(table, 1, 2) == 1
    assert table.loc[table["role"] == "reconnaissance", "count"].tolist() == [8]


def mix_fleet_table():
    from dronego.fleet.selection import add_reconnaissance

    class _Fleet:  # the drone table's sizes of B
        drones = pd.DataFrame(
            {"length_in": [30.0], "width_in": [30.0], "height_in": [22.0], "video": [True],
             "tethered": [False], "speed_kmh": [79.0], "flight_time_min": [40.0]},
            index=pd.Index(["B"], name="drone"),
        )  # fmt: skip

    return add_reconnaissance(paper_table(), 1, 4, _Fleet(), 2)


def mixes_table(hours, days, keeps=None, reaches=None) -> pd.DataFrame:
    n = len(hours)
    return pd.DataFrame(
        {
            "base": 1,
            "mix": range(n),
            "paper": [i == 0 for i in range(n)],
            "extra_drones": [2 * i for i in range(n)],
            "flying_reconnaissance": [2 + 2 * i for i in range(n)],
            "shipped_drones": [f"B:{4 + 4 * i};H:2" for i in range(n)],
            "supporting_days": days,
            "keeps_floor": keeps if keeps is not None else [d >= 30 for d in days],
            "reaches_all": reaches if reaches is not None else [True] * n,
            "surge_multiple": 2.0,
            "hours_to_80": hours,
        }
    )


@pytest.mark.parametrize(
    ("hours", "days", "keeps", "reaches", "expected"),
    [
        ([9.0, 6.0, 4.0, 3.5], [400, 300, 200, 100], None, None, 3),  # fastest
        ([9.0, 6.0, 3.5, 3.5], [400, 300, 200, 100], None, None, 2),  # tie: more stock
        ([9.0, 6.0, 4.0, 3.5], [400, 300, 200, 20], None, None, 2),  # the floor
        ([9.0, 6.0, 4.0, 3.5], [400, 300, 200, 100], None, [True, True, False, True], 3),
        ([9.0, 6.0, 4.0, 3.5], [400, 300, 200, 100], None, [True, True, True, False], 2),
        ([9.0, np.nan, np.nan], [400, 300, 200], None, None, 0),  # NaN never wins
        ([np.nan, np.nan], [400, 300], None, None, 0),  # none reaches: paper
        ([9.0, 6.0], [400, 300], [False, False], None, 0),  # none eligible: paper
    ],
)
def test_the_recommendation_is_the_constrained_argmin(hours, days, keeps, reaches, expected):
    table = mixes_table(hours, days, keeps, reaches)
    mix, reason = choose_mix(table, 0.8, 30)
    assert mix == expected, reason
    rec = recommend(table, 0.8, 30)
    assert rec["mix"].tolist() == [expected]
    assert rec["paper_hours_to_target"].iloc[0] == table["hours_to_80"].iloc[0] or np.isnan(
        table["hours_to_80"].iloc[0]
    )
    marked = mark_recommended(table, rec)
    assert marked["recommended"].tolist() == [i == expected for i in range(len(table))]


def test_settings_errors_name_the_key():
    with pytest.raises(ConfigError, match=r"tradeoff\.min_supporting_days"):
        TradeoffSettings(min_supporting_days=-1)
    with pytest.raises(ConfigError, match=r"tradeoff\.step_drones"):
        TradeoffSettings(step_drones=0)
    config = {
        "tradeoff": {"min_supporting_days": 30, "step_drones": 2, "max_drones": 6, "target": 0.8,
                     "time_limit_s": 15, "iteration_limit": None, "k": [1, 2, 4]},
        "bases": {"k_max": 4},
        "fleet": {"fill": "paper"},
        "campaign": {"targets": [0.5, 0.8, 0.95]},
    }  # fmt: skip
    with pytest.raises(ConfigError, match=r"tradeoff.k: \[4\] bases for 3 destination"):
        check_tradeoff(config, 3)
    assert check_tradeoff(config, 5).k == (1, 2, 4)
    config["tradeoff"]["k"] = None  # 1 to bases.k_max
    assert check_tradeoff(config, 5).k == (1, 2, 3, 4)
    config["tradeoff"]["k"] = [1, 2, 4]
    config["tradeoff"]["target"] = 0.9
    with pytest.raises(ConfigError, match=r"tradeoff\.target"):
        check_tradeoff(config, 5)


def test_a_papers_fill_that_leaves_drones_out_is_an_error(fleet, destinations):
    table = paper_table()
    table.loc[table["drone"] == "H", "count"] = 40  # 40 tethered boxes fill any container
    with pytest.raises(InputDataError, match="base 1: the paper's fill leaves drones out"):
        container_mixes(table, ASSIGNMENT, destinations, fleet, TradeoffSettings(), 2)


def test_spares_do_not_fly():
    """A base delivering with C and filming with B ships 2 of each (spares_factor 2): one of
    each flies, the other is a spare (the column ``flying`` of select_fleet)."""
    table = pd.DataFrame(
        {
            "base": [1, 1, 1],
            "drone": ["C", "B", "H"],
            "role": ["delivery", "reconnaissance", "tethered"],
            "count": [2, 2, 2],
            "flying": [1, 1, 2],
        }
    )
    assert base_drones(table, 1) == 1
    assert flying_delivery_drones(table, 1, 2) == 1
    # a table of before the column: the legacy counting
    assert base_drones(table.drop(columns="flying"), 1) == 2


def test_a_given_pool_becomes_client_visits_in_order_once():
    """The sweep's pool starts from the main pool's routes: each route's client cells, in the
    order it flies over them, each once; cells that are no client (the base, roads out of
    reach) are left out."""
    from types import SimpleNamespace

    from dronego.campaign.pools import given_visits

    graph = SimpleNamespace(cells=np.array([10, 11, 12, 13, 14, 15]))
    prepared = SimpleNamespace(graph=graph, nodes=np.array([0, 2, 3, 5]))  # base 10; 12, 13, 15
    routes = [np.array([10, 11, 12, 13, 12, 10]), np.array([10, 15, 14, 13, 10]), np.array([10])]
    assert given_visits(prepared, routes) == [[1, 2], [3, 2], []]
