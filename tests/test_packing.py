"""Exact cargo-bay packing: known answers, the paper's plan table, and property tests against an
independent validator and a brute-force search."""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from dronego.fleet.cargo import cargo_bay_plans, undecided_plans
from dronego.fleet.packing import pack_bin
from dronego.fleet.ranges import compute_ranges

from validators import check_placements

MED1, MED2, MED3 = ("MED1", (14, 7, 5)), ("MED2", (5, 8, 5)), ("MED3", (12, 7, 4))
BAY1, BAY2 = (8, 10, 14), (24, 20, 20)


def validate(bin_size, boxes, result):
    check_placements(
        bin_size, [(p.name, p.x, p.y, p.z, p.dx, p.dy, p.dz) for p in result.placements], boxes
    )


def test_bay_1_holds_at_most_two_med1():
    two = pack_bin(BAY1, [MED1, MED1])
    assert two.feasible
    validate(BAY1, [MED1, MED1], two)
    three = pack_bin(BAY1, [MED1] * 3)
    assert not three.feasible and three.reason.startswith("bound: box volume")


def test_med1_and_med3_fit_bay_1_but_not_himas_plan():
    plan = pack_bin(BAY1, [MED1, MED3])
    assert plan.feasible
    validate(BAY1, [MED1, MED3], plan)
    assert not pack_bin(BAY1, [MED1, MED1, MED3]).feasible


def test_search_proves_infeasibility_beyond_the_bounds():
    # Two 4x4x1 slabs stack in a 5x5x2 bin; two 3x3x3 cubes pass both bounds (each fits,
    # 54 <= 125) in a 5x5x5 bin but need 6 along some axis: only the search can tell.
    assert pack_bin((5, 5, 2), [("a", (4, 4, 1)), ("b", (4, 4, 1))]).feasible
    result = pack_bin((5, 5, 5), [("a", (3, 3, 3)), ("b", (3, 3, 3))])
    assert not result.feasible and result.reason.startswith("exhausted search")


def test_paper_plan_table(fleet, destinations):
    """The two longest-D feasible plans of each destination equal the paper's table 1."""
    plans, placements = cargo_bay_plans(
        destinations, fleet, compute_ranges(destinations, fleet, 1.3)
    )
    top = plans[plans["rank"] <= 2].sort_values(["destination", "rank"])
    got = {(r.destination, r.drone): round(r.D_km, 2) for r in top.itertuples()}
    assert got == {
        ("CMC", "B"): 36.00,
        ("CMC", "C"): 31.39,
        ("HIMA", "C"): 28.44,
        ("HIMA", "F"): 27.19,
        ("HPS", "B"): 40.13,
        ("HPS", "C"): 32.72,
        ("PRCH", "F"): 23.21,
        ("PRCH", "C"): 18.97,
        ("HPA", "B"): 47.06,
        ("HPA", "C"): 35.16,
    }
    sizes = {"MED1": MED1[1], "MED2": MED2[1], "MED3": MED3[1]}
    for dest, by_drone in placements.items():
        row = plans[(plans["destination"] == dest)].iloc[0]
        expected = [(n, sizes[n]) for n in sizes for _ in range(int(row[n]))]
        for placement in by_drone.values():
            check_placements(
                placement["bay_in"],
                [
                    (b["name"], b["x"], b["y"], b["z"], b["dx"], b["dy"], b["dz"])
                    for b in placement["boxes"]
                ],
                expected,
            )
    reasons = plans.set_index(["destination", "drone"])["reason"]
    assert reasons[("HIMA", "B")].startswith("bound")
    assert reasons[("PRCH", "B")] == "too heavy: 12 lb > payload 8 lb"


def brute_force_feasible(bin_size, boxes) -> bool:
    """Try every integer position and rotation of every box (tiny instances only)."""

    def fits(k, placed):
        if k == len(boxes):
            return True
        for r in set(itertools.permutations(boxes[k][1])):
            for x in range(bin_size[0] - r[0] + 1):
                for y in range(bin_size[1] - r[1] + 1):
                    for z in range(bin_size[2] - r[2] + 1):
                        box = (x, y, z, *r)
                        if all(
                            not (
                                x < o[0] + o[3]
                                and o[0] < x + r[0]
                                and y < o[1] + o[4]
                                and o[1] < y + r[1]
                                and z < o[2] + o[5]
                                and o[2] < z + r[2]
                            )
                            for o in placed
                        ):
                            if fits(k + 1, [*placed, box]):
                                return True
        return False

    return fits(0, [])


dims = st.tuples(st.integers(1, 4), st.integers(1, 4), st.integers(1, 4))


@settings(max_examples=150, deadline=None)
@given(
    bin_size=st.tuples(st.integers(1, 5), st.integers(1, 5), st.integers(1, 4)),
    sizes=st.lists(dims, min_size=1, max_size=3),
)
def test_exact_decision_agrees_with_brute_force(bin_size, sizes):
    boxes = [(f"b{i}", s) for i, s in enumerate(sizes)]
    result = pack_bin(bin_size, boxes)
    if result.feasible:
        validate(bin_size, boxes, result)
    else:
        assert not brute_force_feasible(bin_size, boxes), f"claimed infeasible: {result.reason}"


@settings(max_examples=60, deadline=None)
@given(
    counts=st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(0, 3)),
    bay=st.sampled_from([BAY1, BAY2, (10, 10, 10), (15, 8, 10)]),
)
def test_medical_plans_are_valid_or_bounded(counts, bay):
    boxes = [MED1] * counts[0] + [MED2] * counts[1] + [MED3] * counts[2]
    result = pack_bin(bay, boxes)
    if result.feasible:
        validate(bay, boxes, result)
    else:
        volume = sum(a * b * c for _, (a, b, c) in boxes)
        assert result.reason.startswith(("bound", "exhausted"))
        if result.reason.startswith("bound: box volume"):
            assert volume > bay[0] * bay[1] * bay[2]


HARD = [("c", (3, 4, 5))] * 12 + [("d", (7, 7, 7))] * 2


def test_search_limit_is_an_undecided_outcome_not_a_crash():
    result = pack_bin((20, 20, 20), HARD, node_limit=10)
    assert not result.feasible and not result.decided and result.placements == []
    assert result.outcome == "search limit"
    assert result.reason == "search limit: 10 nodes (undecided)"
    # Decided results say so.
    assert pack_bin(BAY1, [MED1, MED3]).outcome == "placed"
    assert pack_bin(BAY1, [MED1] * 3).outcome == "does not fit"
    assert pack_bin((5, 5, 5), [("a", (3, 3, 3)), ("b", (3, 3, 3))]).outcome == "does not fit"


def test_plans_show_the_outcome_and_keep_undecided_plans(fleet, destinations):
    ranges = compute_ranges(destinations, fleet, 1.3)
    plans, _ = cargo_bay_plans(destinations, fleet, ranges)
    assert set(plans["outcome"]) == {"placed", "too heavy", "does not fit"}
    assert (plans["feasible"] == (plans["outcome"] == "placed")).all()
    by = plans.set_index(["destination", "drone"])["outcome"]
    assert by[("PRCH", "B")] == "too heavy" and by[("HIMA", "B")] == "does not fit"
    assert undecided_plans(plans).empty
    # A node limit too small for any packing search leaves every packing undecided.
    tiny, tiny_placements = cargo_bay_plans(destinations, fleet, ranges, node_limit=0)
    heavy = tiny["reason"].str.startswith("too heavy")
    assert (tiny.loc[heavy, "outcome"] == "too heavy").all()
    packed = tiny[~heavy & ~tiny["reason"].str.startswith("bound")]
    assert len(packed) > 0 and (packed["outcome"] == "search limit").all()
    assert (packed["reason"] == "search limit: 0 nodes (undecided)").all()
    assert not packed["feasible"].any() and packed["D_km"].isna().all()
    assert packed["rank"].isna().all() and tiny_placements == {}
    assert len(undecided_plans(tiny)) == len(packed)
