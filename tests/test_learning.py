"""Experience learning: the Elman network's gradients, training, learned proposals in the walk
engine (against the literal reference), replay of routes and the batch comparison."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from dronego.analysis.learning import (
    Elman,
    LearningSettings,
    TrainingSettings,
    compare_batches,
    evaluate,
    experience_batches,
    masked_softmax,
    pad_batch,
    train,
    uniform_loss,
)
from dronego.errors import InputDataError
from dronego.walk.engine import replay, simulate
from dronego.walk.lattice import OFFSETS
from dronego.walk.reference import assert_agrees, mean_gaps, reference_batch, summary
from dronego.walk.steps import feature_count

from helpers import ORIGIN, route_length_m, rugged_field, settings, small_field


def random_sequences(rng, lengths, dim=6, moves=4):
    """Sequences of random inputs, random feasibility (at least one move) and a feasible move."""
    out = []
    for n in lengths:
        x = rng.normal(size=(n, dim))
        feasible = rng.random((n, moves)) < 0.7
        feasible[np.arange(n), rng.integers(0, moves, n)] = True
        y = np.array([rng.choice(np.flatnonzero(f)) for f in feasible])
        out.append((x, feasible, y))
    return out


def test_gradients_match_finite_differences():
    """Backpropagation through time against central differences, every weight, on a batch of
    sequences of different lengths (padding steps must not contribute)."""
    rng = np.random.default_rng(0)
    network = Elman.initial(6, 5, 4, rng)
    network.W *= 1.5  # a recurrent matrix far from zero, so the time dependence matters
    network.b += rng.normal(scale=0.3, size=5)
    network.c += rng.normal(scale=0.3, size=4)
    batch = pad_batch(random_sequences(rng, [7, 3, 5]))
    loss, grads = network.loss_and_gradients(*batch)
    assert loss > 0
    eps = 1e-6
    for name, value in network.parameters().items():
        numeric = np.zeros_like(value)
        for index in np.ndindex(value.shape):
            keep = value[index]
            value[index] = keep + eps
            up, _ = network.loss_and_gradients(*batch)
            value[index] = keep - eps
            down, _ = network.loss_and_gradients(*batch)
            value[index] = keep
            numeric[index] = (up - down) / (2 * eps)
        error = np.abs(numeric - grads[name]).max() / max(1e-8, np.abs(numeric).max())
        assert error < 1e-6, (name, error)
        assert np.abs(grads[name]).max() > 0, name


def test_masked_softmax_is_zero_off_the_feasible_moves():
    logits = np.array([[3.0, 1.0, -2.0, 800.0], [0.0, 0.0, 0.0, 0.0]])
    feasible = np.array([[True, True, True, False], [False, True, False, False]])
    p = masked_softmax(logits, feasible)
    assert p[0, 3] == 0 and np.isclose(p[0, :3].sum(), 1)
    assert p[0, 0] / p[0, 1] == pytest.approx(math.exp(2.0))
    np.testing.assert_allclose(p[1], [0, 1, 0, 0])


def test_training_learns_a_rule_that_needs_the_recurrence():
    """The move to make is the one whose input flag was set two steps earlier: only the
    hidden state can carry it. Training must beat the uniform proposal by far."""
    rng = np.random.default_rng(1)
    sequences = []
    for _ in range(160):
        n = 12
        flags = rng.integers(0, 4, n)
        x = np.zeros((n, 4))
        x[np.arange(n), flags] = 1.0
        y = np.concatenate([rng.integers(0, 4, 2), flags[:-2]])
        sequences.append((x, np.ones((n, 4), bool), y))
    network, history = train(
        sequences,
        TrainingSettings(hidden=12, epochs=60, batch_routes=16, learning_rate=0.02),
        rng,
        progress=lambda message: None,
    )
    assert list(history["epoch"]) == list(range(61))
    assert history["uniform_validation_loss"].iloc[0] == pytest.approx(math.log(4))
    loss, accuracy = evaluate(network, sequences)
    assert accuracy > 0.75  # 10 of 12 moves per sequence are predictable (the first 2 are not)
    assert loss < 0.6 * math.log(4)
    assert history["validation_loss"].min() == pytest.approx(
        history["validation_loss"].iloc[1:].min()
    )


def test_network_file_round_trip_and_a_wrong_file(tmp_path):
    network = Elman.initial(20, 8, 8, np.random.default_rng(2))
    network.save(tmp_path / "n.npz", base=1, mix=0.5)
    again = Elman.load(tmp_path / "n.npz")
    for name, value in network.parameters().items():
        np.testing.assert_array_equal(value, getattr(again, name))
    np.savez(tmp_path / "other.npz", weights=np.zeros(3))
    with pytest.raises(InputDataError, match=r"other\.npz: not a DroneGo network"):
        Elman.load(tmp_path / "other.npz")


def test_replay_reproduces_the_engine_routes():
    """Replaying the engine's routes gives their distance (the 3-D length of the route,
    computed in the test from the elevation, on steep terrain where a two-cell move's middle
    cell matters), a K move per step that rebuilds the route, the feasible moves of each state
    and inputs that start at home with no previous move."""
    field = rugged_field()
    s = settings(K=12)
    result = simulate(field, ORIGIN, s, np.arange(300), seed=5)
    routes = [result.route(i) for i in range(300)]
    steps = replay(field, ORIGIN, s, routes)
    length = np.array([route_length_m(field, route) for route in routes])
    width = field.grid.width
    two_cell = [
        np.any((np.abs(np.diff(r // width)) == 2) | (np.abs(np.diff(r % width)) == 2))
        for r in routes
    ]
    assert sum(two_cell) > 100  # the routes make two-cell moves
    np.testing.assert_allclose(result.table["distance_m"], length, rtol=1e-12)
    np.testing.assert_allclose(steps.distance_m, length, rtol=1e-12)
    for (x, feasible, move), route in zip(steps.sequences(), routes, strict=True):
        assert len(move) == len(route) - 1
        rows, cols = np.divmod(route, width)
        np.testing.assert_array_equal(np.diff(rows), OFFSETS[move, 0])
        np.testing.assert_array_equal(np.diff(cols), OFFSETS[move, 1])
        assert feasible[np.arange(len(move)), move].all()
        if len(move):
            assert x.shape[1] == feature_count(12)
            assert (x[0, 12:24] == 0).all() and (x[0, 24:] == 0).all()
            assert x[1:, 12:24][np.arange(len(move) - 1), move[:-1]].tolist() == [1.0] * (
                len(move) - 1
            )
            r, c = rows[0], cols[0]
            for k, (dr, dc) in enumerate(OFFSETS[:12]):
                inside = 0 <= r + dr < width and 0 <= c + dc < width
                assert feasible[0, k] == (inside and field.land[r + dr, c + dc] == 1)
                if feasible[0, k]:
                    assert x[0, k] == pytest.approx(field.importance[r + dr, c + dc])
    with pytest.raises(InputDataError, match="not one of the K moves"):
        replay(field, ORIGIN, settings(K=4), routes)


def strong_network(K, seed=3):
    """A random network whose proposals are far from uniform."""
    rng = np.random.default_rng(seed)
    network = Elman.initial(feature_count(K), 6, K, rng)
    network.U *= 3.0
    network.V *= 4.0
    network.c += rng.normal(scale=1.5, size=K)
    return network


@pytest.mark.parametrize("K", [8, 12])
def test_learned_proposals_agree_with_the_reference(K):
    """With a network in the proposal, the engine (direct sampling with P(accept j) = q_j
    f_j) and the literal reference (draw from q, accept with f) agree within 4 standard
    errors, and both differ clearly from uniform proposals."""
    field = small_field()
    s = settings(K=K, mfd_m=3000.0)
    network = strong_network(K)
    n_engine, n_ref = 20000, 2500
    engine = simulate(field, ORIGIN, s, np.arange(n_engine), seed=11, network=network, mix=0.8)
    table = engine.table
    ref = summary(
        reference_batch(
            field,
            ORIGIN,
            K,
            table["alpha"][:n_ref],
            table["beta"][:n_ref],
            s.mfd_m,
            s.decay,
            s.max_proposals,
            seed=13,
            network=network,
            mix=0.8,
        )
    )
    assert_agrees(table, ref)
    uniform = simulate(field, ORIGIN, s, np.arange(n_engine), seed=11).table
    gaps = mean_gaps(uniform, ref)
    assert any(gap > 2 * bound for gap, bound in gaps.values()), gaps  # the network matters


def test_learned_walks_do_not_depend_on_threads_and_bad_networks_are_errors():
    field = small_field()
    s = settings()
    network = strong_network(8)
    one = simulate(field, ORIGIN, s, np.arange(500), seed=3, threads=1, network=network, mix=0.5)
    two = simulate(field, ORIGIN, s, np.arange(500), seed=3, threads=2, network=network, mix=0.5)
    pd.testing.assert_frame_equal(one.table, two.table)
    np.testing.assert_array_equal(one.cells, two.cells)
    plain = simulate(field, ORIGIN, s, np.arange(500), seed=3)
    assert not plain.table["coverage"].equals(one.table["coverage"])
    with pytest.raises(Exception, match=r"learning\.mix"):
        simulate(field, ORIGIN, s, np.arange(5), seed=3, network=network, mix=1.5)
    with pytest.raises(InputDataError, match="K = 4 needs"):
        simulate(field, ORIGIN, settings(K=4), np.arange(5), seed=3, network=network, mix=0.5)


def test_compare_batches_pairs_the_walkers():
    without = pd.DataFrame(
        {
            "walker": [1, 2, 3, 4],
            "outcome": ["home", "exhausted", "home", "home"],
            "coverage": [1.0, 2.0, 3.0, 4.0],
            "distance_m": [10.0, 20.0, 30.0, 40.0],
        }
    )
    with_ = without.assign(outcome=["home"] * 4, coverage=[2.0, 2.0, 5.0, 4.0])
    batch = pd.concat(
        [without.assign(learning="without"), with_.iloc[::-1].assign(learning="with")]
    )
    table = compare_batches(batch, top=2, resamples=200).set_index("learning")
    assert table.loc["without", "feasible_share"] == 0.75
    assert table.loc["with", "feasible_share"] == 1.0
    assert table.loc["with", "mean_coverage_all"] == 3.25
    assert table.loc["without", "mean_coverage_feasible"] == pytest.approx(8 / 3)
    assert table.loc["without", "mean_distance_feasible_m"] == pytest.approx(80 / 3)
    assert table.loc["with", "top2_coverage_feasible"] == 4.5
    assert table.loc["with", "best_coverage_feasible"] == 5.0
    # all walkers: (1, 0, 2, 0); walkers feasible in both (1, 3, 4): (1, 2, 0)
    assert table.loc["with", "paired_coverage_difference_all"] == pytest.approx(0.75)
    assert table.loc["with", "paired_coverage_difference_feasible"] == pytest.approx(1.0)
    assert table.loc["with", "paired_feasible_walkers"] == 3
    assert table.loc["with", "paired_feasible_share_difference"] == pytest.approx(0.25)
    assert table.loc["with", "best_coverage_feasible_difference"] == 1.0  # 5 - 4
    assert table.loc["with", "top2_coverage_feasible_difference"] == 1.0  # 4.5 - 3.5
    assert table.loc["without", "paired_coverage_difference_all"] == 0
    lo, hi = table.loc[
        "with", ["paired_coverage_difference_all_lo", "paired_coverage_difference_all_hi"]
    ]
    assert lo < 0.75 < hi
    other = batch.copy()
    other.loc[other["learning"] == "with", "walker"] += 10
    with pytest.raises(ValueError, match="same walkers"):
        compare_batches(other)


def test_best_and_top_intervals_are_bootstrapped_on_the_feasible_routes():
    # 2000 walkers; the exhausted half has coverage 100 + x, which must never enter the
    # feasible figures or their intervals.
    rng = np.random.default_rng(4)
    n = 2000
    home = np.arange(n) % 2 == 0
    coverage = np.where(home, rng.exponential(5.0, n), 100 + rng.exponential(5.0, n))
    without = pd.DataFrame(
        {
            "walker": np.arange(n),
            "outcome": np.where(home, "home", "exhausted"),
            "coverage": coverage,
            "distance_m": 1.0,
        }
    )
    better = without.assign(coverage=np.where(home, 2 * coverage, coverage))
    batch = pd.concat([without.assign(learning="without"), better.assign(learning="with")])
    table = compare_batches(batch, top=10, resamples=300, seed=1).set_index("learning")
    feasible = np.sort(coverage[home])[::-1]
    for name, factor in (("without", 1.0), ("with", 2.0)):
        row = table.loc[name]
        assert row["best_coverage_feasible"] == pytest.approx(factor * feasible[0])
        assert row["top10_coverage_feasible"] == pytest.approx(factor * feasible[:10].mean())
        # a percentile interval of resampled feasible routes: below the best feasible route
        assert row["best_coverage_feasible_lo"] <= row["best_coverage_feasible_hi"]
        assert row["best_coverage_feasible_hi"] <= factor * feasible[0] + 1e-9
        assert row["top10_coverage_feasible_lo"] < row["top10_coverage_feasible"]
        assert row["top10_coverage_feasible"] < row["top10_coverage_feasible_hi"]
        assert row["top10_coverage_feasible_hi"] < factor * feasible[0]
    # doubling every feasible coverage doubles the paired differences, walker by walker
    row = table.loc["with"]
    assert row["paired_coverage_difference_feasible"] == pytest.approx(feasible.mean())
    assert row["top10_coverage_feasible_difference_lo"] > 0
    assert row["paired_coverage_difference_all"] == pytest.approx(coverage[home].sum() / n)


def test_experience_batches_walk_the_same_new_walkers_three_times():
    field = small_field()
    s = settings(mfd_m=3000.0)
    first = simulate(field, ORIGIN, s, np.arange(400), seed=4)
    table = first.table.assign(route=[first.route(i) for i in range(400)])
    learning = LearningSettings(
        train_routes=40,
        mix=0.5,
        walkers_per_base=300,
        training=TrainingSettings(hidden=6, epochs=3),
    )
    networks, history, second = experience_batches(
        field, ORIGIN, s, table, learning, seed=4, base=1, progress=lambda m: None
    )
    assert set(networks) == {"learned", "control"}
    assert set(history["network"]) == {"learned", "control"}
    assert (history["routes"] == 40).all()
    batch = second.table
    assert list(batch["learning"].unique()) == ["without", "with", "control"]
    by = {name: group.reset_index(drop=True) for name, group in batch.groupby("learning")}
    for name in ("with", "control"):
        assert by[name]["walker"].tolist() == list(range(400, 700))
        np.testing.assert_array_equal(by[name]["alpha"], by["without"]["alpha"])
    assert len(second.offsets) == len(batch) + 1
    # The "without" condition is exactly the plain engine on those walkers.
    plain = simulate(field, ORIGIN, s, np.arange(400, 700), seed=4).table
    np.testing.assert_array_equal(by["without"]["coverage"], plain["coverage"])
    few = table[table["outcome"] != "home"].head(5)
    with pytest.raises(InputDataError, match="base 1: the first batch has 0 feasible routes"):
        experience_batches(field, ORIGIN, s, few, learning, seed=4, base=1)


def test_uniform_loss_is_the_mean_log_of_the_feasible_moves():
    f = np.array([[True, True, False, False], [True, True, True, True]])
    assert uniform_loss([(np.zeros((2, 1)), f, np.zeros(2, int))]) == pytest.approx(
        (math.log(2) + math.log(4)) / 2
    )
