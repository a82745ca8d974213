"""Experience learning (docs/model.md section 7): an Elman network, written with numpy, that learns
the moves of the best routes of a first batch, and the comparison of a second batch walked
with and without it.

The network reads, at every state of a walk, the inputs of
:func:`dronego.walk.engine.replay` (the walker's importance of each candidate, the previous
move, the offset and distance from home, s / MFD) and gives a distribution over the K moves:
h_t = tanh(U x_t + W h_{t-1} + b), P(move k) = softmax(V h_t + c) over the feasible moves.
It is trained by backpropagation through time on the cross-entropy of the moves the routes
made.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from dronego.analysis.sensitivity import mean_interval
from dronego.data.field import Field
from dronego.errors import InputDataError
from dronego.files import atomic_path
from dronego.walk.engine import WalkResult, WalkSettings, replay, simulate

log = logging.getLogger(__name__)

PARAMETERS = ("U", "W", "b", "V", "c")


@dataclass
class Elman:
    """Weights: ``U`` (hidden, inputs), ``W`` (hidden, hidden), ``b`` (hidden,),
    ``V`` (moves, hidden), ``c`` (moves,)."""

    U: np.ndarray
    W: np.ndarray
    b: np.ndarray
    V: np.ndarray
    c: np.ndarray

    @classmethod
    def initial(cls, inputs: int, hidden: int, moves: int, rng: np.random.Generator) -> Elman:
        """Glorot-uniform input and output weights, a scaled orthogonal recurrent matrix
        (spectral radius 0.9) and zero biases."""

        def glorot(rows, cols):
            limit = math.sqrt(6.0 / (rows + cols))
            return rng.uniform(-limit, limit, size=(rows, cols))

        q, _ = np.linalg.qr(rng.normal(size=(hidden, hidden)))
        return cls(
            glorot(hidden, inputs),
            0.9 * q,
            np.zeros(hidden),
            glorot(moves, hidden),
            np.zeros(moves),
        )

    @property
    def shape(self) -> tuple[int, int, int]:
        """(inputs, hidden, moves)."""
        return self.U.shape[1], self.U.shape[0], self.V.shape[0]

    def parameters(self) -> dict[str, np.ndarray]:
        return {name: getattr(self, name) for name in PARAMETERS}

    def copy(self) -> Elman:
        return Elman(*(getattr(self, name).copy() for name in PARAMETERS))

    def forward(self, inputs: np.ndarray, feasible: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hidden states (T + 1, B, hidden; the first all zero) and move probabilities
        (T, B, moves; 0 on infeasible moves) of a batch: ``inputs`` (T, B, inputs),
        ``feasible`` (T, B, moves) bool with at least one True per step."""
        steps, batch, _ = inputs.shape
        states = np.zeros((steps + 1, batch, self.U.shape[0]))
        logits = np.empty((steps, batch, self.V.shape[0]))
        for t in range(steps):
            states[t + 1] = np.tanh(inputs[t] @ self.U.T + states[t] @ self.W.T + self.b)
            logits[t] = states[t + 1] @ self.V.T + self.c
        return states, masked_softmax(logits, feasible)

    def loss_and_gradients(
        self, inputs: np.ndarray, feasible: np.ndarray, moves: np.ndarray, valid: np.ndarray
    ) -> tuple[float, dict[str, np.ndarray]]:
        """Mean cross-entropy (nats per move) of the ``moves`` (T, B) int at the ``valid``
        (T, B) bool steps, and its gradient for every weight (backpropagation through time)."""
        states, probs = self.forward(inputs, feasible)
        count = max(int(valid.sum()), 1)
        steps, batch = moves.shape
        rows, cols = np.nonzero(valid)
        loss = -float(np.log(probs[rows, cols, moves[rows, cols]]).sum()) / count
        dlogits = probs.copy()
        dlogits[rows, cols, moves[rows, cols]] -= 1.0
        dlogits *= valid[..., None] / count
        grads = {name: np.zeros_like(value) for name, value in self.parameters().items()}
        dh_next = np.zeros((batch, self.U.shape[0]))
        for t in range(steps - 1, -1, -1):
            h = states[t + 1]
            grads["V"] += dlogits[t].T @ h
            grads["c"] += dlogits[t].sum(axis=0)
            da = (dlogits[t] @ self.V + dh_next) * (1.0 - h * h)
            grads["U"] += da.T @ inputs[t]
            grads["W"] += da.T @ states[t]
            grads["b"] += da.sum(axis=0)
            dh_next = da @ self.W
        return loss, grads

    def save(self, path: str | os.PathLike[str], **metadata: float | int | str) -> None:
        """Write the weights (and scalar ``metadata``) as a .npz file, atomically."""
        with atomic_path(path) as tmp, open(tmp, "wb") as handle:
            np.savez(handle, **self.parameters(), **{k: np.asarray(v) for k, v in metadata.items()})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Elman:
        """Read weights written by :meth:`save`; a file without them is an error naming it."""
        with np.load(path) as data:
            missing = [name for name in PARAMETERS if name not in data]
            if missing:
                raise InputDataError(f"{path}: not a DroneGo network (missing {missing})")
            return cls(*(data[name].astype(np.float64) for name in PARAMETERS))


def masked_softmax(logits: np.ndarray, feasible: np.ndarray) -> np.ndarray:
    """Softmax over the last axis restricted to ``feasible`` entries (0 elsewhere)."""
    shifted = np.where(feasible, logits, -np.inf)
    top = shifted.max(axis=-1, keepdims=True)
    weights = np.where(feasible, np.exp(shifted - np.where(np.isfinite(top), top, 0.0)), 0.0)
    return weights / weights.sum(axis=-1, keepdims=True)


Sequence3 = tuple[np.ndarray, np.ndarray, np.ndarray]


def pad_batch(sequences: Sequence[Sequence3]) -> tuple[np.ndarray, ...]:
    """Stack (inputs, feasible, moves) sequences of different lengths, time first: returns
    inputs (T, B, D), feasible (T, B, K), moves (T, B), valid (T, B). Padding steps are
    invalid and have every move feasible."""
    steps = max(len(s[2]) for s in sequences)
    batch = len(sequences)
    dim, moves = sequences[0][0].shape[1], sequences[0][1].shape[1]
    inputs = np.zeros((steps, batch, dim))
    feasible = np.ones((steps, batch, moves), dtype=bool)
    target = np.zeros((steps, batch), dtype=np.int64)
    valid = np.zeros((steps, batch), dtype=bool)
    for i, (x, f, y) in enumerate(sequences):
        n = len(y)
        inputs[:n, i], feasible[:n, i], target[:n, i], valid[:n, i] = x, f, y, True
    return inputs, feasible, target, valid


@dataclass(frozen=True)
class TrainingSettings:
    """``hidden`` units; ``epochs`` passes over the training routes in minibatches of
    ``batch_routes``; Adam with step ``learning_rate``; gradients clipped to norm ``clip``;
    ``validation_share`` of the routes held out (the weights of the epoch with the lowest
    validation loss are kept)."""

    hidden: int = 16
    epochs: int = 30
    batch_routes: int = 32
    learning_rate: float = 0.01
    clip: float = 5.0
    validation_share: float = 0.2


def uniform_loss(sequences: Sequence[Sequence3]) -> float:
    """Cross-entropy (nats per move) of proposing uniformly among the feasible moves."""
    counts = np.concatenate([f.sum(axis=1) for _, f, _ in sequences])
    return float(np.log(counts).mean())


def evaluate(network: Elman, sequences: Sequence[Sequence3]) -> tuple[float, float]:
    """(mean cross-entropy per move, share of moves that are the network's most likely)."""
    inputs, feasible, moves, valid = pad_batch(sequences)
    _, probs = network.forward(inputs, feasible)
    rows, cols = np.nonzero(valid)
    loss = -float(np.log(probs[rows, cols, moves[rows, cols]]).mean())
    accuracy = float((probs.argmax(axis=-1)[rows, cols] == moves[rows, cols]).mean())
    return loss, accuracy


def train(
    sequences: Sequence[Sequence3],
    settings: TrainingSettings,
    rng: np.random.Generator,
    progress: Callable[[str], None] = log.info,
) -> tuple[Elman, pd.DataFrame]:
    """Train a network on route sequences (see :func:`pad_batch`). Returns the network of the
    epoch with the lowest validation loss and the history: per epoch the training and
    validation loss (nats per move), validation accuracy and the uniform proposal's loss."""
    sequences = [s for s in sequences if len(s[2]) > 0]
    if len(sequences) < 2:
        raise InputDataError(
            f"experience learning needs at least 2 routes with moves, got {len(sequences)}"
        )
    order = rng.permutation(len(sequences))
    n_val = min(len(sequences) - 1, max(1, round(settings.validation_share * len(sequences))))
    validation = [sequences[i] for i in order[:n_val]]
    training = [sequences[i] for i in order[n_val:]]
    dim, moves = training[0][0].shape[1], training[0][1].shape[1]
    network = Elman.initial(dim, settings.hidden, moves, rng)
    first = {name: np.zeros_like(v) for name, v in network.parameters().items()}
    second = {name: np.zeros_like(v) for name, v in network.parameters().items()}
    beta1, beta2, eps, step = 0.9, 0.999, 1e-8, 0
    val_loss, val_acc = evaluate(network, validation)
    rows = [dict(epoch=0, train_loss=np.nan, validation_loss=val_loss, validation_accuracy=val_acc)]
    best, best_loss = network.copy(), val_loss
    for epoch in range(1, settings.epochs + 1):
        losses, weights = [], []
        shuffled = rng.permutation(len(training))
        for start in range(0, len(training), settings.batch_routes):
            batch = [training[i] for i in shuffled[start : start + settings.batch_routes]]
            inputs, feasible, target, valid = pad_batch(batch)
            loss, grads = network.loss_and_gradients(inputs, feasible, target, valid)
            norm = math.sqrt(sum(float((g * g).sum()) for g in grads.values()))
            scale = min(1.0, settings.clip / norm) if norm > 0 else 1.0
            step += 1
            for name, value in network.parameters().items():
                g = grads[name] * scale
                first[name] = beta1 * first[name] + (1 - beta1) * g
                second[name] = beta2 * second[name] + (1 - beta2) * g * g
                m_hat = first[name] / (1 - beta1**step)
                v_hat = second[name] / (1 - beta2**step)
                value -= settings.learning_rate * m_hat / (np.sqrt(v_hat) + eps)
            losses.append(loss)
            weights.append(int(valid.sum()))
        train_loss = float(np.average(losses, weights=weights))
        val_loss, val_acc = evaluate(network, validation)
        rows.append(
            dict(
                epoch=epoch,
                train_loss=train_loss,
                validation_loss=val_loss,
                validation_accuracy=val_acc,
            )
        )
        if val_loss < best_loss:
            best, best_loss = network.copy(), val_loss
        progress(
            f"epoch {epoch}/{settings.epochs}: training loss {train_loss:.4f}, validation loss "
            f"{val_loss:.4f}, accuracy {val_acc:.3f} (nats per move)"
        )
    history = pd.DataFrame(rows)
    history["uniform_validation_loss"] = uniform_loss(validation)
    return best, history


def _top_mean(coverage: np.ndarray, home: np.ndarray, top: int) -> tuple[np.ndarray, np.ndarray]:
    """Best and mean of the ``top`` best feasible coverages of each row of ``coverage``
    (walkers in columns, ``home`` marks the feasible ones); NaN where a row has none."""
    values = np.where(home, coverage, -np.inf)
    k = min(top, values.shape[1])
    best_k = -np.partition(-values, k - 1, axis=1)[:, :k]
    finite = np.isfinite(best_k)
    count = finite.sum(axis=1)
    with np.errstate(invalid="ignore"):
        mean = np.where(finite, best_k, 0.0).sum(axis=1) / count
        best = np.where(count > 0, best_k.max(axis=1), np.nan)
    return best, np.where(count > 0, mean, np.nan)


def bootstrap_top(
    coverage: np.ndarray,
    home: np.ndarray,
    reference_coverage: np.ndarray,
    reference_home: np.ndarray,
    top: int,
    resamples: int,
    rng: np.random.Generator,
    chunk: int = 100,
) -> dict[str, tuple[float, float]]:
    """Percentile 95 % bootstrap intervals of the best and the top-``top`` mean feasible
    coverage of a condition and of their differences to the reference condition. The same
    walkers (by position) are resampled for both conditions, so the differences are paired.
    Returns ``{name: (lo, hi)}`` for best, top, best_difference and top_difference."""
    n = len(coverage)
    draws: dict[str, list[np.ndarray]] = {k: [] for k in ("best", "top", "best_d", "top_d")}
    for start in range(0, resamples, chunk):
        idx = rng.integers(0, n, size=(min(chunk, resamples - start), n))
        best, mean = _top_mean(coverage[idx], home[idx], top)
        ref_best, ref_mean = _top_mean(reference_coverage[idx], reference_home[idx], top)
        draws["best"].append(best)
        draws["top"].append(mean)
        draws["best_d"].append(best - ref_best)
        draws["top_d"].append(mean - ref_mean)
    out = {}
    for key, name in (
        ("best", "best"),
        ("top", "top"),
        ("best_d", "best_difference"),
        ("top_d", "top_difference"),
    ):
        values = np.concatenate(draws[key])
        values = values[np.isfinite(values)]
        out[name] = (
            tuple(float(v) for v in np.percentile(values, [2.5, 97.5]))
            if len(values)
            else (np.nan, np.nan)
        )
    return out


def compare_batches(
    batch: pd.DataFrame, top: int = 10, resamples: int = 1000, seed: int = 0
) -> pd.DataFrame:
    """Compare the conditions of a second batch (column ``learning``; ``without`` is the
    reference) walked by the same walkers (docs/model.md section 7). Every column names its
    population: ``_all`` is all walkers, ``_feasible`` the feasible routes (outcome home).

    Per condition: the feasible share (of all walkers); mean coverage of all walkers and of
    the feasible routes; the best and the mean of the ``top`` best feasible coverages, with
    percentile bootstrap intervals (``resamples`` resamples of the walkers, seeded by
    ``seed``); mean distance (m) of both populations. Against ``without``, walker by walker:
    the feasible indicator's difference (of all walkers), the coverage difference of all
    walkers and of the walkers whose route is feasible in both conditions
    (``paired_feasible_walkers`` of them), and the paired bootstrap difference of the best
    and top-``top`` feasible coverage. Intervals are 95 % (t intervals for means)."""
    reference = batch[batch["learning"] == "without"].set_index("walker").sort_index()
    if reference.empty:
        raise ValueError("the batch has no 'without' condition to compare against")
    ref_home = (reference["outcome"] == "home").to_numpy()
    ref_coverage = reference["coverage"].to_numpy(float)
    rng = np.random.default_rng(seed)
    rows = []
    for name, table in batch.groupby("learning", sort=False):
        table = table.set_index("walker").sort_index()
        if not table.index.equals(reference.index):
            raise ValueError(f"condition {name!r} does not hold the same walkers as 'without'")
        home = (table["outcome"] == "home").to_numpy()
        coverage = table["coverage"].to_numpy(float)
        distance = table["distance_m"].to_numpy(float)
        feasible = np.sort(coverage[home])[::-1]
        row: dict[str, float | int | str] = {
            "learning": name,
            "walkers": len(table),
            "feasible_routes": int(home.sum()),
        }
        for key, values in (
            ("feasible_share", home.astype(float)),
            ("mean_coverage_all", coverage),
            ("mean_coverage_feasible", feasible),
        ):
            row[key], row[f"{key}_lo"], row[f"{key}_hi"] = mean_interval(values)
        intervals = bootstrap_top(coverage, home, ref_coverage, ref_home, top, resamples, rng)
        row["best_coverage_feasible"] = feasible[0] if len(feasible) else np.nan
        row["best_coverage_feasible_lo"], row["best_coverage_feasible_hi"] = intervals["best"]
        key = f"top{top}_coverage_feasible"
        row[key] = feasible[:top].mean() if len(feasible) else np.nan
        row[f"{key}_lo"], row[f"{key}_hi"] = intervals["top"]
        row["mean_distance_all_m"] = float(distance.mean())
        row["mean_distance_feasible_m"] = float(distance[home].mean()) if home.any() else np.nan
        both = home & ref_home
        row["paired_feasible_walkers"] = int(both.sum())
        for key, values in (
            ("paired_feasible_share_difference", home.astype(float) - ref_home),
            ("paired_coverage_difference_all", coverage - ref_coverage),
            ("paired_coverage_difference_feasible", (coverage - ref_coverage)[both]),
        ):
            row[key], row[f"{key}_lo"], row[f"{key}_hi"] = mean_interval(values)
        reference_feasible = np.sort(ref_coverage[ref_home])[::-1]
        for key, mine, theirs, interval in (
            ("best_coverage_feasible_difference", feasible[:1], reference_feasible[:1], "best"),
            (
                f"top{top}_coverage_feasible_difference",
                feasible[:top],
                reference_feasible[:top],
                "top",
            ),
        ):
            row[key] = mine.mean() - theirs.mean() if len(mine) and len(theirs) else np.nan
            row[f"{key}_lo"], row[f"{key}_hi"] = intervals[f"{interval}_difference"]
        rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class LearningSettings:
    """``train_routes``: best feasible routes of the first batch the network learns from
    (the control network learns from as many feasible routes drawn at random); ``mix``: the
    network's weight in the proposal; ``walkers_per_base``: the second batch."""

    train_routes: int
    mix: float
    walkers_per_base: int
    training: TrainingSettings


def experience_batches(
    field: Field,
    origin: tuple[int, int],
    walk_settings: WalkSettings,
    first_batch: pd.DataFrame,
    settings: LearningSettings,
    seed: int,
    base: int,
    progress: Callable[[str], None] = log.info,
) -> tuple[dict[str, Elman], pd.DataFrame, WalkResult]:
    """docs/model.md section 7 for one base.

    Trains the network on the ``train_routes`` best feasible routes of ``first_batch`` (its
    walker table with routes) and a control network on as many feasible routes drawn at
    random, then walks a second batch of ``walkers_per_base`` new walkers (indices after the
    first batch's) three times on the same seeds: without learning, with the network and
    with the control. Returns the networks (``learned``, ``control``), the training history
    of both (column ``network``) and the second batch, all three conditions (column
    ``learning`` of its table: without, with, control).
    """
    feasible = first_batch[first_batch["outcome"] == "home"]
    if len(feasible) < 2:
        raise InputDataError(
            f"base {base}: the first batch has {len(feasible)} feasible routes; experience "
            "learning needs at least 2"
        )
    n = min(settings.train_routes, len(feasible))
    rng = np.random.default_rng([seed, base])
    best = feasible.sort_values(["coverage", "walker"], ascending=[False, True]).head(n)
    drawn = feasible.iloc[np.sort(rng.choice(len(feasible), size=n, replace=False))]
    networks, histories = {}, []
    for name, routes in (("learned", best), ("control", drawn)):
        steps = replay(field, origin, walk_settings, [np.asarray(r) for r in routes["route"]])
        progress(f"base {base}: training the {name} network on {n} routes, {len(steps.move)} moves")
        network, history = train(steps.sequences(), settings.training, rng, progress)
        networks[name] = network
        histories.append(history.assign(network=name, routes=n))
    start = int(first_batch["walker"].max()) + 1
    walkers = np.arange(start, start + settings.walkers_per_base, dtype=np.int64)
    tables, offsets, cells = [], [np.zeros(1, dtype=np.int64)], []
    for name, network in (
        ("without", None),
        ("with", networks["learned"]),
        ("control", networks["control"]),
    ):
        result = simulate(
            field,
            origin,
            walk_settings,
            walkers,
            seed,
            network=network,
            mix=settings.mix if network is not None else 0.0,
            origin_name=f"base {base}",
        )
        tables.append(result.table.assign(learning=name))
        offsets.append(result.offsets[1:] + offsets[-1][-1])
        cells.append(result.cells)
        home = float((result.table["outcome"] == "home").mean())
        progress(
            f"base {base}, second batch ({name}): feasible share {home:.3f}, "
            f"mean coverage {result.table['coverage'].mean():.2f}"
        )
    second = WalkResult(
        pd.concat(tables, ignore_index=True), np.concatenate(offsets), np.concatenate(cells)
    )
    return networks, pd.concat(histories, ignore_index=True), second


def learning_settings(learning: Mapping[str, Any]) -> LearningSettings:
    """:class:`LearningSettings` of the config's ``learning`` section (its ``experiment`` key
    names the first batch and is not a setting)."""
    return LearningSettings(
        train_routes=learning["train_routes"],
        mix=learning["mix"],
        walkers_per_base=learning["walkers_per_base"],
        training=TrainingSettings(
            hidden=learning["hidden"],
            epochs=learning["epochs"],
            batch_routes=learning["batch_routes"],
            learning_rate=learning["learning_rate"],
            validation_share=learning["validation_share"],
        ),
    )


def compare_bases(walks: pd.DataFrame, seed: int) -> pd.DataFrame:
    """:func:`compare_batches` of every base's second batch (column ``base`` of ``walks``),
    each with its own bootstrap seed (``seed`` + base), in base order."""
    tables = []
    for base, batch in walks.groupby("base", sort=True):
        table = compare_batches(batch, seed=seed + int(base))
        table.insert(0, "base", base)
        tables.append(table)
    return pd.concat(tables, ignore_index=True)
