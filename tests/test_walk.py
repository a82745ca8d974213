"""The walk engine: agreement with the plain-Python reference, reproducibility, bad input."""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from dronego.errors import ConfigError, InputDataError
from dronego.walk.batch import summarise, summary_log
from dronego.walk.engine import (
    importance_classes,
    lognormal_moments,
    simulate,
    write_walks,
)
from dronego.walk.lattice import OFFSETS, PAD, FieldArrays, prepare_tables
from dronego.walk.reference import assert_agrees, reference_batch, summary
from dronego.walk.shards import shard_walkers
from dronego.walk.steps import step_length

from helpers import ORIGIN, route_length_m, rugged_field, settings, small_field

#: Off the roads: every first move is equally likely, along the rows or the columns.
OFF_ROAD = (10, 16)
FIELDS = {"small": small_field, "rugged": rugged_field}


#: Home push: gamma = 8 (s / MFD - 0.5)^3 is -1 at home, so f = clip(p_road - p_home) nearly
#: cancels and whether a walker gets away, and how fast, hangs on the exact home distances.
HOME_PUSH = dict(model="preliminary", alpha=8.0, beta=0.5, K=8, mfd_m=3000.0)


@pytest.mark.parametrize(
    "case",
    [
        dict(),
        dict(model="preliminary", alpha=0.2, beta=0.3, K=12, gamma_distance="radial"),
        dict(K=4, decay=1.0, max_proposals=40),
        dict(model="preliminary", alpha=50.0, beta=0.05, mfd_m=4000.0),
        # The 3-D step length and the two segments of a two-cell move over its middle cell.
        dict(field="rugged", K=12),
        # The home distance (Euclidean, in cells) of every candidate.
        HOME_PUSH,
        # gamma from the straight distance to home, not the distance travelled.
        dict(HOME_PUSH, gamma_distance="radial"),
        # MFD just above a round trip along the columns (2 x 100.011 m) and below one along
        # the rows (2 x 100.045 m): back home with s > MFD is exhausted, not a feasible route.
        dict(origin=OFF_ROAD, model="preliminary", alpha=5.0, beta=0.0, K=4, mfd_m=200.05),
    ],
    ids=[
        "K8-modified",
        "K12-preliminary-radial",
        "K4-nodecay-stalls",
        "K8-strong-home-pull",
        "K12-rugged-terrain",
        "K8-home-push",
        "K8-home-push-radial",
        "K4-back-home-beyond-MFD",
    ],
)
def test_engine_agrees_with_the_reference(case):
    """Outcome shares and mean coverage, moves, distance and proposals of the engine (20 000
    walkers, direct sampling) and of the literal reference (3 000 other walkers, one proposal
    at a time) agree within 4 standard errors. The last four cases are built so that a wrong
    3-D step length (2-D, or straight over a two-cell move's middle cell), home distance
    (Manhattan, Chebyshev), gamma distance (travelled for radial) or classification of a
    walker back home with s > MFD moves some figure by well over 4 standard errors."""
    case = dict(case)
    field = FIELDS[case.pop("field", "small")]()
    origin = case.pop("origin", ORIGIN)
    s = settings(**case)
    n_engine, n_ref = 20000, 3000
    engine = simulate(field, origin, s, np.arange(n_engine), seed=7).table
    ref = summary(
        reference_batch(
            field,
            origin,
            s.K,
            engine["alpha"][:n_ref],
            engine["beta"][:n_ref],
            s.mfd_m,
            s.decay,
            s.max_proposals,
            seed=99,
            radial=s.gamma_distance == "radial",
        )
    )
    assert_agrees(engine, ref)
    if case.get("max_proposals") == 40:
        assert (engine["outcome"] == "stalled").mean() > 0.05  # the case exercises stalling
        assert (engine.loc[engine["outcome"] == "stalled", "proposals"] == 40).all()


@pytest.mark.parametrize("terrain", ["small", "rugged"])
def test_routes_are_walks_on_land_with_consistent_figures(terrain):
    field = FIELDS[terrain]()
    for K in (4, 8, 12):
        result = simulate(field, ORIGIN, settings(K=K), np.arange(300), seed=3)
        allowed = {tuple(o) for o in OFFSETS[:K]}
        width = field.grid.width
        for i, row in result.table.iterrows():
            cells = result.route(i)
            assert cells[0] == ORIGIN[0] * width + ORIGIN[1]
            assert len(cells) == row["moves"] + 1
            r, c = np.divmod(cells, width)
            assert (field.land[r, c] == 1).all()
            steps = set(zip(np.diff(r).tolist(), np.diff(c).tolist(), strict=True))
            assert steps <= allowed
            # Distance: the route's 3-D length, computed here from the elevation.
            assert row["distance_m"] == pytest.approx(route_length_m(field, cells), rel=1e-12)
            if row["outcome"] == "home":
                assert cells[-1] == cells[0] and row["moves"] > 0
                assert row["distance_m"] <= 2500
            elif row["outcome"] == "exhausted":
                assert row["distance_m"] >= 2500
            assert row["proposals"] >= row["moves"]
            # Coverage: field importance over distinct visited cells (and overflown ones).
            visited = set(cells.tolist())
            for a, b in itertools.pairwise(cells):
                if abs(a // width - b // width) == 2 or abs(a % width - b % width) == 2:
                    visited.add((a + b) // 2)
            expected = sum(float(field.importance.flat[v]) for v in visited)
            assert row["coverage"] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("K", [4, 8, 12])
def test_back_home_beyond_mfd_is_exhausted_not_a_feasible_route(K):
    """docs/model.md section 6 step 7: a walker back on its base with s <= MFD has a feasible route
    (``home``); back with s > MFD it ran out of battery on the way (``exhausted``). MFD lies
    just above a round trip along the columns (2 x 100.011 m) and below one along the rows
    (2 x 100.045 m) or over a diagonal (2 x 141.4 m), so both happen often."""
    field = small_field()
    mfd = 200.05
    s = settings(model="preliminary", alpha=5.0, beta=0.0, K=K, mfd_m=mfd)
    result = simulate(field, OFF_ROAD, s, np.arange(5000), seed=3)
    table = result.table
    base = OFF_ROAD[0] * field.grid.width + OFF_ROAD[1]
    routes = [result.route(i) for i in range(len(table))]
    back = np.array([len(r) > 1 and r[-1] == base for r in routes])
    length = np.array([route_length_m(field, r) for r in routes])
    np.testing.assert_allclose(table["distance_m"], length, rtol=1e-12)
    home = (table["outcome"] == "home").to_numpy()
    assert (length[home] <= mfd).all()
    np.testing.assert_array_equal(home, back & (length <= mfd))
    beyond = back & (length > mfd)
    assert beyond.mean() > 0.1 and home.sum() > 0  # the case exercises both
    assert (table.loc[beyond, "outcome"] == "exhausted").all()
    # The reference classifies alike.
    ref = reference_batch(
        field, OFF_ROAD, K, table["alpha"][:1000], table["beta"][:1000], mfd, 0.5, 2000, seed=5
    )
    ref_back = np.array([moves > 0 and route[-1] == OFF_ROAD for _, moves, *_, route in ref])
    ref_length = np.array([distance for _, _, _, distance, _, _ in ref])
    ref_home = np.array([outcome == "home" for outcome, *_ in ref])
    np.testing.assert_array_equal(ref_home, ref_back & (ref_length <= mfd))
    assert (ref_back & (ref_length > mfd)).mean() > 0.1
    # s == MFD exactly on getting back (flat ground, MFD two steps) is still a feasible route.
    flat = small_field()
    flat.elevation[:] = 0
    exact = simulate(flat, OFF_ROAD, dataclasses.replace(s, mfd_m=200.0), np.arange(2000), 3)
    ends = np.array([exact.route(i)[-1] == base for i in range(2000)])
    at_mfd = ends & (exact.table["distance_m"] == 200.0).to_numpy()
    assert at_mfd.sum() > 100
    assert (exact.table.loc[at_mfd, "outcome"] == "home").all()


def test_step_length_is_the_3d_length_over_the_middle_cell():
    """The kernel's step length on a known elevation grid (30 m cells, padded by the
    kernel's preparation) against lengths worked out by hand."""
    elevation = np.array(
        [
            [0, 0, 0, 0, 0],
            [0, 12, 40, 7, 0],
            [0, 30, 100, 55, 0],
            [0, 5, 80, 20, 0],
            [0, 0, 0, 0, 0],
        ],
        dtype=np.float32,
    )
    land = np.ones((5, 5), np.uint8)
    arrays = FieldArrays(land, np.zeros((5, 5), np.uint8), np.zeros(1), elevation, 30.0, 2, 2)
    tables = prepare_tables(arrays, 1000.0, 0.5)
    elev_p, step_offsets, wp = tables.elevation, tables.step_offsets, tables.width

    def length(k, row, col):
        q = (row + PAD) * wp + col + PAD
        return step_length(
            k, q, q + step_offsets[k], elev_p, tables.mid_offsets, tables.horizontal, 30.0
        )

    # K4, north from (2, 2) (100 m) to (1, 2) (40 m).
    assert length(0, 2, 2) == pytest.approx(math.sqrt(30**2 + 60**2), rel=1e-12)
    # K4, east from (3, 1) (5 m) to (3, 2) (80 m).
    assert length(3, 3, 1) == pytest.approx(math.sqrt(30**2 + 75**2), rel=1e-12)
    # Diagonal, south-east from (2, 2) (100 m) to (3, 3) (20 m).
    assert length(7, 2, 2) == pytest.approx(math.sqrt(30**2 + 30**2 + 80**2), rel=1e-12)
    # Diagonal, north-west from (3, 3) (20 m) to (2, 2).
    assert length(4, 3, 3) == pytest.approx(math.sqrt(30**2 + 30**2 + 80**2), rel=1e-12)
    # K12, two cells west from (2, 2) (100 m) over (2, 1) (30 m) to (2, 0) (0 m).
    assert length(10, 2, 2) == pytest.approx(
        math.sqrt(30**2 + 70**2) + math.sqrt(30**2 + 30**2), rel=1e-12
    )
    # K12, two cells north from (3, 2) (80 m) over (2, 2) (100 m) to (1, 2) (40 m): not the
    # straight line sqrt(60^2 + 40^2) = 72.1 m.
    assert length(8, 3, 2) == pytest.approx(
        math.sqrt(30**2 + 20**2) + math.sqrt(30**2 + 60**2), rel=1e-12
    )
    # K12, two cells east from (1, 1) (12 m) over (1, 2) (40 m) to (1, 3) (7 m).
    assert length(11, 1, 1) == pytest.approx(
        math.sqrt(30**2 + 28**2) + math.sqrt(30**2 + 33**2), rel=1e-12
    )


@pytest.mark.parametrize("mfd", [10_000.0, 800.0])
def test_home_table_is_exp_of_minus_the_euclidean_distance(mfd):
    """The kernel's home term of every cell, exp(-distance to home in cells), against numpy:
    exp(-hypot(dr, dc)) on land, 0 at sea and on the padding. With a short MFD the table may
    stop beyond the cells a walker can reach (within MFD / cell + 2 cells of home)."""
    field = small_field()
    origin = (25, 3)  # far off the grid's diagonal and near its edge
    class_values, road_class = importance_classes(field)
    arrays = FieldArrays(field.land, road_class, class_values, field.elevation, 100.0, *origin)
    tables = prepare_tables(arrays, mfd, 0.5)
    home_table, wp = tables.home_table, tables.width
    height, width = field.land.shape
    padded = home_table.reshape(height + 2 * PAD, wp)
    inner = padded[PAD:-PAD, PAD:-PAD]
    rows, cols = np.mgrid[0:height, 0:width]
    distance = np.hypot(rows - origin[0], cols - origin[1])
    expected = np.where(field.land == 1, np.exp(-distance), 0.0)
    reach = distance <= mfd / 100.0 + 2
    np.testing.assert_allclose(inner[reach], expected[reach], rtol=1e-14, atol=0)
    border = np.ones(padded.shape, bool)
    border[PAD:-PAD, PAD:-PAD] = False
    assert (padded[border] == 0).all()
    if mfd > 5000:
        assert reach.all()
    else:
        beyond = inner[~reach]
        assert not reach.all()
        assert ((beyond == 0) | np.isclose(beyond, expected[~reach], rtol=1e-14, atol=0)).all()


def test_same_seed_same_routes_whatever_the_shards_and_threads():
    field = small_field()
    s = settings(K=12)
    whole = simulate(field, ORIGIN, s, np.arange(900), seed=11, threads=2)
    parts = [
        simulate(field, ORIGIN, s, shard_walkers(k, 900, 400), seed=11, threads=1) for k in range(3)
    ]
    table = whole.table
    joined = np.concatenate([p.table["coverage"].to_numpy() for p in parts])
    assert np.array_equal(table["coverage"].to_numpy(), joined)
    assert np.array_equal(
        table["alpha"].to_numpy(), np.concatenate([p.table["alpha"].to_numpy() for p in parts])
    )
    for i in range(900):
        part, j = divmod(i, 400)
        assert np.array_equal(whole.route(i), parts[part].route(j))
    other = simulate(field, ORIGIN, s, np.arange(900), seed=12)
    assert not np.array_equal(other.table["coverage"].to_numpy(), table["coverage"].to_numpy())


def test_lognormal_parameters_have_the_configured_moments():
    mu, sigma = lognormal_moments(0.5, 0.7)
    assert math.exp(mu + sigma**2 / 2) == pytest.approx(0.5)
    assert (math.exp(sigma**2) - 1) * math.exp(2 * mu + sigma**2) == pytest.approx(0.7)
    table = simulate(small_field(), ORIGIN, settings(mfd_m=300.0), np.arange(20000), seed=5).table
    assert table["alpha"].mean() == pytest.approx(0.5, rel=0.05)
    assert table["beta"].mean() == pytest.approx(0.5, rel=0.01)
    assert table["beta"].var() == pytest.approx(0.05, rel=0.05)
    fixed = simulate(
        small_field(),
        ORIGIN,
        settings(model="preliminary", alpha=0.2, beta=0.3),
        np.arange(10),
        seed=5,
    ).table
    assert (fixed["alpha"] == 0.2).all() and (fixed["beta"] == 0.3).all()


def test_trapped_walker_ends_and_zero_acceptance_stalls():
    field = small_field(sea=False)
    field.land[:] = 0
    field.land[10, 10] = 1
    trapped = simulate(field, (10, 10), settings(), np.arange(5), seed=1).table
    assert (trapped["outcome"] == "trapped").all() and (trapped["moves"] == 0).all()
    # alpha so large that gamma * p_home swamps p_road: f = 0 everywhere, never accepted.
    stuck = simulate(
        small_field(),
        ORIGIN,
        settings(model="preliminary", alpha=1e9, beta=0.3, max_proposals=500),
        np.arange(5),
        seed=1,
    ).table
    assert (stuck["outcome"] == "stalled").all() and (stuck["proposals"] == 500).all()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (dict(K=5), r"config key walks\.K: 5 is not one of \(4, 8, 12\)"),
        (dict(mfd_m=0.0), r"config key walks\.mfd_km"),
        (dict(alpha=(0.5, -0.1)), r"config key walks\.alpha\.variance: -0\.1 is negative"),
        (dict(decay=0.0), r"config key walks\.decay"),
    ],
)
def test_bad_settings_name_the_key(change, message):
    with pytest.raises(ConfigError, match=message):
        simulate(small_field(), ORIGIN, settings(**change), np.arange(3), seed=1)


def test_base_at_sea_or_outside_is_an_error():
    with pytest.raises(InputDataError, match="base 2 at row 0, column 0 lies on a sea cell"):
        simulate(small_field(), (0, 0), settings(), np.arange(3), seed=1, origin_name="base 2")
    with pytest.raises(InputDataError, match="outside the field grid"):
        simulate(small_field(), (99, 0), settings(), np.arange(3), seed=1)


def test_shard_parquet_has_the_walker_table_and_routes(tmp_path):
    result = simulate(small_field(), ORIGIN, settings(), np.arange(50), seed=2)
    write_walks(result, tmp_path / "shard.parquet", base=1, experiment="modified")
    table = pq.read_table(tmp_path / "shard.parquet")
    shard_columns = "walker base alpha beta outcome moves proposals distance_m coverage route"
    assert {*shard_columns.split(), "experiment"} <= set(table.column_names)
    routes = table.column("route").to_pylist()
    assert routes[7] == result.route(7).tolist()
    with pytest.raises(ConfigError, match="shard 3 does not exist"):
        shard_walkers(3, 50, 20)


def test_walk_benchmark_prints_its_figures(capsys, root, mirror, tmp_path):
    from dronego.bench import main

    # Without results/ the benchmark builds the field from the data in the repository and
    # uses the paper's base 1; a small run keeps the test short.
    project = tmp_path / "project"
    project.mkdir()
    (project / "config").symlink_to(root / "config")
    (project / "data").symlink_to(root / "data")
    assert (
        main(
            [
                "walks",
                "--root",
                str(project),
                "--walkers",
                "300",
                "--reference-walkers",
                "5",
                "--repeat",
                "1",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "the paper's base 1" in out and "compile (cold, empty numba cache)" in out
    assert "engine, 1 thread(s): 300 walks" in out
    assert "engine with a learned proposal (Elman, 16 hidden units, mix 0.5)" in out
    assert "reference (plain Python), 1 thread: 5 walks" in out
    assert "x the reference per core (target >= 500)" in out


def test_a_batch_without_feasible_routes_warns_naming_the_key_and_prints_no_nan(tmp_path):
    """A max flight distance of 50 m, shorter than one 100 m step: no walker of base 2 comes
    home. Its summary row counts 0 feasible routes with empty route columns (no "nan"
    in the CSV), and its log records are a count and a WARNING naming walks.mfd_km, while
    base 1 (2.5 km) keeps its route figures."""
    field = small_field()
    long = simulate(field, ORIGIN, settings(), np.arange(200), seed=5).table.assign(base=1)
    short = simulate(field, ORIGIN, settings(mfd_m=50.0), np.arange(200), seed=5).table
    walks = pd.concat([long, short.assign(base=2)], ignore_index=True).assign(experiment="tiny")
    summary = summarise(walks).set_index("base")
    assert summary.loc[2, "feasible_routes"] == 0 and summary.loc[2, "share_home"] == 0
    assert summary.loc[1, "feasible_routes"] > 0
    summary.reset_index().round(6).to_csv(tmp_path / "summary.csv", index=False)
    assert "nan" not in (tmp_path / "summary.csv").read_text().lower()
    records = summary_log(summary.reset_index(), 0.05)
    assert not any("nan" in text.lower() for _, text in records)
    warnings = [text for level, text in records if level == logging.WARNING]
    assert len(warnings) == 1
    assert "base 2" in warnings[0] and "walks.mfd_km = 0.05 km" in warnings[0]
    exhausted = 100 * summary.loc[2, "share_exhausted"]
    assert (
        "no feasible route" in warnings[0]
        and f"outcomes: exhausted {exhausted:.1f} %" in warnings[0]
    )
    info = [text for level, text in records if level == logging.INFO]
    assert info[0].startswith("tiny base 1: 200 walkers") and "% trivial" in info[0]
    assert info[1] == "tiny base 2: 200 walkers, feasible share 0.000; 0 feasible routes"
    null = summary_log(summary.reset_index(), None)
    assert "walks.mfd_km null: the reconnaissance drone's MFD" in null[-1][1]
