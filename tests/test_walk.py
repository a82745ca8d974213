"""The walk engine: agreement with the plain-Python reference, reproducibility, bad input."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pyarrow.parquet as pq
import pytest

from dronego.errors import ConfigError, InputDataError
from dronego.field import Field
from dronego.grid import grid_for_bounds
from dronego.walk.batch import shard_walkers
from dronego.walk.engine import WalkSettings, lognormal_moments, simulate, write_walks
from dronego.walk.kernel import OFFSETS

from conftest import ALBERS
from walk_reference import assert_agrees, reference_batch, summary


def small_field(size=31, sea=True):
    """A size x size field of 100 m cells: a sloping plane, two roads, a sea bay."""
    grid = grid_for_bounds((0, 0, size * 100.0, size * 100.0), 100.0, 0, ALBERS)
    rows, cols = np.mgrid[0:size, 0:size]
    land = np.ones((size, size), np.uint8)
    if sea:
        land[:6, :10] = 0
        land[20:24, 20:] = 0
    importance = np.zeros((size, size), np.float32)
    importance[size // 2, :] = 2.0
    importance[:, 5] = math.sqrt(2)
    importance[land == 0] = 0
    elevation = (3.0 * rows + 1.5 * cols).astype(np.float32) * land
    return Field(grid, elevation, importance, land, np.ones_like(land))


ORIGIN = (15, 16)


def settings(**kw):
    base = dict(
        model="modified",
        alpha=(0.5, 0.7),
        beta=(0.5, 0.05),
        K=8,
        decay=0.5,
        mfd_m=2500.0,
        gamma_distance="travelled",
        max_proposals=2000,
    )
    base.update(kw)
    return WalkSettings(**base)


@pytest.mark.parametrize(
    "case",
    [
        dict(),
        dict(model="preliminary", alpha=0.2, beta=0.3, K=12, gamma_distance="radial"),
        dict(K=4, decay=1.0, max_proposals=40),
        dict(model="preliminary", alpha=50.0, beta=0.05, mfd_m=4000.0),
    ],
    ids=["K8-modified", "K12-preliminary-radial", "K4-nodecay-stalls", "K8-strong-home-pull"],
)
def test_engine_agrees_with_the_reference(case):
    """Outcome shares and mean coverage, moves, distance and proposals of the engine (20 000
    walkers, direct sampling) and of the literal reference (3 000 other walkers, one proposal
    at a time) agree within 4 standard errors."""
    field = small_field()
    s = settings(**case)
    n_engine, n_ref = 20000, 3000
    engine = simulate(field, ORIGIN, s, np.arange(n_engine), seed=7).table
    ref = summary(
        reference_batch(
            field,
            ORIGIN,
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


def test_routes_are_walks_on_land_with_consistent_figures():
    field = small_field()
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
            if row["outcome"] == "home":
                assert cells[-1] == cells[0] and row["moves"] > 0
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
    assert {
        "walker",
        "base",
        "alpha",
        "beta",
        "outcome",
        "moves",
        "proposals",
        "distance_m",
        "coverage",
        "route",
        "experiment",
    } <= set(table.column_names)
    routes = table.column("route").to_pylist()
    assert routes[7] == result.route(7).tolist()
    with pytest.raises(ConfigError, match="shard 3 does not exist"):
        shard_walkers(3, 50, 20)


def test_walk_benchmark_prints_its_figures(capsys, root, mirror, tmp_path):
    from dronego.bench import main

    # Without results/ the benchmark builds the field from the mirror and uses the paper's
    # base 1; a small run keeps the test short.
    project = tmp_path / "project"
    project.mkdir()
    for name in ("config", "tests"):
        (project / name).symlink_to(root / name)
    (tmp_path / "shared" / "data").mkdir(parents=True)
    (tmp_path / "shared" / "data" / "puerto-rico").symlink_to(mirror)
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
