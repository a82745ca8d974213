"""Container filling: validity of every placement, fill ratio, proportions and supporting days."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dronego.container import (
    days_volume_bound,
    pack_container,
    passes_door,
    rotation_label,
    supporting_days,
)
from dronego.errors import InputDataError

from validators import check_placements

CONTAINER, DOOR = (231, 92, 94), (92, 89)
PACKAGES = {"MED1": (14, 7, 5), "MED2": (5, 8, 5), "MED3": (12, 7, 4)}
DRONES = {
    "A": (45, 45, 25),
    "B": (30, 30, 22),
    "C": (60, 50, 30),
    "F": (40, 40, 25),
    "H": (65, 75, 41),
}


def check(packing, drones, demand):
    items = packing.items()
    expected = [(n, DRONES[n]) for n, _, c in drones for _ in range(c)]
    expected += [(r.name, PACKAGES[r.name]) for r in items[items["kind"] == "package"].itertuples()]
    check_placements(
        CONTAINER,
        items[["name", "x", "y", "z", "dx", "dy", "dz"]].itertuples(index=False),
        expected,
    )
    counts = packing.counts("package")
    assert set(counts) <= {n for n, d in demand.items() if d > 0}
    return counts


@pytest.mark.parametrize(
    ("drones", "demand"),
    [
        ([("B", DRONES["B"], 4), ("H", DRONES["H"], 2)], {"MED1": 1, "MED2": 0, "MED3": 0}),
        ([("B", DRONES["B"], 4), ("H", DRONES["H"], 2)], {"MED1": 1, "MED2": 0, "MED3": 1}),
        (
            [("F", DRONES["F"], 2), ("B", DRONES["B"], 2), ("H", DRONES["H"], 2)],
            {"MED1": 5, "MED2": 2, "MED3": 3},
        ),
        (
            [("C", DRONES["C"], 2), ("B", DRONES["B"], 2), ("H", DRONES["H"], 2)],
            {"MED1": 4, "MED2": 1, "MED3": 3},
        ),
    ],
)
def test_base_containers_are_valid_full_and_proportional(drones, demand):
    packing = pack_container(CONTAINER, drones, PACKAGES, demand, door=DOOR)
    assert not packing.unplaced
    counts = check(packing, drones, demand)
    assert packing.fill_ratio() >= 0.85
    days = supporting_days(counts, demand)
    drone_volume = sum(math.prod(d) * c for _, d, c in drones)
    bound = days_volume_bound(CONTAINER, drone_volume, PACKAGES, demand)
    assert 0.85 * bound <= days <= bound
    for name, per_day in demand.items():
        if per_day:
            assert counts[name] >= days * per_day


@settings(max_examples=25, deadline=None)
@given(
    n_b=st.integers(0, 6),
    n_c=st.integers(0, 3),
    n_h=st.integers(0, 2),
    demand=st.tuples(st.integers(0, 5), st.integers(0, 5), st.integers(0, 5)),
)
def test_random_configurations_are_valid(n_b, n_c, n_h, demand):
    drones = [(n, DRONES[n], c) for n, c in (("B", n_b), ("C", n_c), ("H", n_h)) if c]
    wanted = dict(zip(PACKAGES, demand, strict=True))
    packing = pack_container(CONTAINER, drones, PACKAGES, wanted, door=DOOR)
    assert not packing.unplaced  # these drone sets always fit
    check(packing, drones, wanted)
    if any(demand):
        assert packing.fill_ratio() >= 0.85


def test_door_and_rotation_helpers():
    assert passes_door((65, 75, 41), DOOR) and not passes_door((95, 95, 10), DOOR)
    with pytest.raises(InputDataError, match="does not pass the door"):
        pack_container(CONTAINER, [("X", (95, 95, 10), 1)], PACKAGES, {"MED1": 1}, door=DOOR)
    assert rotation_label((14, 7, 5), (7, 5, 14)) == "WHL"
    assert rotation_label((5, 8, 5), (5, 5, 8)) == "LHW"
    assert supporting_days({"MED1": 10, "MED3": 7}, {"MED1": 2, "MED2": 0, "MED3": 3}) == 2


def test_packing_benchmark_prints_its_figures(capsys, root, tmp_path):
    from dronego.bench import main

    # Without results/ the benchmark falls back on the paper's container configurations.
    (tmp_path / "config").symlink_to(root / "config")
    assert main(["packing", "--root", str(tmp_path), "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "35 (destination, drone) decisions, 27 feasible" in out
    assert "containers (the paper's table 3)" in out
    assert out.count("fill ratio") == 3
