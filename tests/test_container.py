"""Container filling: validity of every placement, fill ratio, proportions and supporting days."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dronego.errors import InputDataError
from dronego.fleet.container import (
    days_volume_bound,
    pack_container,
    passes_door,
    rotation_label,
    supporting_days,
)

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
    """Validity (inside, no overlap, the expected boxes) and the fill ratio, computed from the
    item table independently of the packing's own bookkeeping; returns package counts."""
    items = packing.items()
    expected = [(n, DRONES[n]) for n, _, c in drones for _ in range(c)]
    expected += [(r.name, PACKAGES[r.name]) for r in items[items["kind"] == "package"].itertuples()]
    check_placements(
        CONTAINER,
        items[["name", "x", "y", "z", "dx", "dy", "dz"]].itertuples(index=False),
        expected,
    )
    volume = int((items["dx"] * items["dy"] * items["dz"]).sum())
    assert packing.fill_ratio() == pytest.approx(volume / (231 * 92 * 94), rel=1e-12)
    counts = items[items["kind"] == "package"]["name"].value_counts().to_dict()
    assert counts == packing.counts("package")
    assert set(counts) <= {n for n, d in demand.items() if d > 0}
    return counts


def empty_space(packing) -> np.ndarray:
    """1-inch cells of the container no box occupies."""
    free = np.ones(CONTAINER, bool)
    for r in packing.items().itertuples():
        free[r.x : r.x + r.dx, r.y : r.y + r.dy, r.z : r.z + r.dz] = False
    return free


def fits_somewhere(free: np.ndarray, dims) -> bool:
    """Whether a box of edges ``dims`` (any rotation) fits wholly in the free cells, by a 3-D
    summed-area table of the occupied cells."""
    used = np.zeros(tuple(n + 1 for n in free.shape), np.int64)
    used[1:, 1:, 1:] = (~free).cumsum(0).cumsum(1).cumsum(2)
    for a, b, c in set(itertools.permutations(dims)):
        if a > free.shape[0] or b > free.shape[1] or c > free.shape[2]:
            continue
        box = (
            used[a:, b:, c:]
            - used[:-a, b:, c:]
            - used[a:, :-b, c:]
            - used[a:, b:, :-c]
            + used[:-a, :-b, c:]
            + used[:-a, b:, :-c]
            + used[a:, :-b, :-c]
            - used[:-a, :-b, :-c]
        )
        if (box == 0).any():
            return True
    return False


CASES = [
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
]


@pytest.mark.parametrize(("drones", "demand"), CASES)
def test_base_containers_are_valid_full_and_proportional(drones, demand):
    packing = pack_container(CONTAINER, drones, PACKAGES, demand, door=DOOR)
    assert not packing.unplaced
    counts = check(packing, drones, demand)
    assert packing.fill_ratio() >= 0.85
    # Supporting days: whole days of every demanded type, computed here from the counts.
    days = min(counts.get(n, 0) // d for n, d in demand.items() if d)
    assert supporting_days(counts, demand) == days
    # Demand-proportional: at least 85 % of the days the free volume could hold at most.
    drone_volume = sum(math.prod(d) * c for _, d, c in drones)
    day_volume = sum(d * math.prod(PACKAGES[n]) for n, d in demand.items())
    bound = (231 * 92 * 94 - drone_volume) // day_volume
    assert days_volume_bound(CONTAINER, drone_volume, PACKAGES, demand) == bound
    assert 0.85 * bound <= days <= bound
    # Maximal: no package of a demanded type fits anywhere in the space left.
    free = empty_space(packing)
    for name, per_day in demand.items():
        if per_day:
            assert not fits_somewhere(free, PACKAGES[name]), f"a {name} still fits"


SAME = (5, 8, 5)  # three package types of one size: wherever one fits, all fit


@settings(max_examples=12, deadline=None)
@given(
    demand=st.tuples(st.integers(1, 6), st.integers(0, 6), st.integers(0, 6)),
    n_b=st.integers(0, 4),
)
def test_same_size_packages_follow_the_demand_within_one_layer(demand, n_b):
    """Each layer goes to the type furthest behind its demand (in days), so with packages of
    one size every type's days exceed the lowest by at most one of its own layers."""
    names = ("P1", "P2", "P3")
    wanted = dict(zip(names, demand, strict=True))
    drones = [("B", DRONES["B"], n_b)] if n_b else []
    packing = pack_container(CONTAINER, drones, dict.fromkeys(names, SAME), wanted)
    counts = packing.counts("package")
    days = {n: counts.get(n, 0) / d for n, d in wanted.items() if d}
    lowest = min(days.values())
    for name, d in days.items():
        # A layer holds at most the largest face of one of the type's blocks.
        layer = max(b.count // min(b.nx, b.ny, b.nz) for b in packing.blocks if b.name == name)
        assert d - lowest <= layer / wanted[name] + 1e-9, (name, days, layer)
    volume = sum(math.prod(SAME) * c for c in counts.values())
    assert volume + 30 * 30 * 22 * n_b == packing.packed_volume()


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
