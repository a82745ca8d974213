"""The shared route layer: every share of reach is over land (dronego.routes.reach)."""

import numpy as np
import pandas as pd

from dronego.analysis.combine import combine_base_routes
from dronego.planner.tables import compare_with_walk
from dronego.routes.reach import reach_cells, reach_importance

from helpers import toy_field

#: A flat 21 x 21 field of 100 m cells, the base at row 10, column 2. A sea channel (column
#: 5, rows 0 to 17) separates it from road cell (10, 8), 600 m away in a straight line, well
#: within a disc of radius MFD / 2 = 1000 m, but some 1.85 km away over land (round the
#: channel's end at row 18): beyond the round trip of 2 km. Road cell (10, 3) is next to the
#: base; road cell (2, 14) is out of reach both ways.
BASE = (10, 2)
MFD_M = 2000.0
ROADS = {(10, 3): 2.0, (10, 8): 5.0, (2, 14): 7.0, BASE: 1.0}


def channel_field():
    return toy_field(21, ROADS, sea=[(r, 5) for r in range(18)])


def test_reach_is_the_over_land_round_trip_not_the_disc():
    field = channel_field()
    width = field.grid.width
    cells = reach_cells(field, BASE, MFD_M)
    assert sorted(cells.tolist()) == sorted([BASE[0] * width + BASE[1], 10 * width + 3])
    # The straight-line disc of radius MFD / 2 would also hold (10, 8): 1 + 2 + 5.
    assert reach_importance(field, BASE, MFD_M) == 3.0
    # Without the channel the same cell is within reach.
    assert reach_importance(toy_field(21, ROADS), BASE, MFD_M) == 8.0


def _routes_table(width):
    base = BASE[0] * width + BASE[1]
    routes = [[base, base + 1, base], [base, base + 1, base + 1 + width, base]]
    return pd.DataFrame(
        {
            "walker": [0, 1],
            "outcome": ["home", "home"],
            "coverage": [3.0, 3.0],
            "route": [np.array(r, dtype=np.int64) for r in routes],
        }
    )


def test_combine_divides_by_the_reach_over_land():
    field = channel_field()
    walks = _routes_table(field.grid.width)
    pairs, chosen, _ = combine_base_routes(walks, field, BASE, MFD_M, 10, 1)
    assert (pairs["reach_importance"] == 3.0).all()
    assert np.allclose(pairs["reach_normalised"], pairs["NC"] / 3.0)
    assert np.allclose(chosen["reach_normalised"], chosen["union_NC"] / 3.0)


def test_planner_comparison_divides_by_the_reach_over_land():
    field = channel_field()
    plans = _routes_table(field.grid.width).assign(
        base=1,
        problem="single",
        vehicle=1,
        bound=10.0,
        bound_model=10.0,
        start_coverage=3.0,
        claimed=3.0,
        wall_s=1.0,
        iterations=10,
        time_limit_s=1.0,
        iteration_limit=10,
        prepare_s=0.1,
        clients=2,
    )
    bases = pd.DataFrame({"base": [1], "row": [BASE[0]], "col": [BASE[1]]})
    walk_summary = pd.DataFrame({"base": [1], "best_coverage_feasible": [1.5]})
    walk_fleet = pd.DataFrame(columns=["base", "order", "union_NC"])
    summary, _ = compare_with_walk(
        plans.iloc[:1], field, bases, walk_summary, walk_fleet, MFD_M, "modified"
    )
    row = summary.iloc[0]
    assert row["reach_importance"] == 3.0
    assert row["reach_normalised"] == row["coverage"] / 3.0
    assert row["walk_reach_normalised"] == 1.5 / 3.0
