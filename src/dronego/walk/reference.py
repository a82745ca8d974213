"""Plain-Python reference of the biased random walk, written from docs/model.md section 6 literally:
one uniform proposal at a time, accepted with probability clip(f), a dict as the walker's own
importance copy. Slow by design: it is what the compiled engine is checked against (the tests)
and timed against (``python -m dronego.bench walks``).

It shares no code with the engine it checks (:mod:`dronego.walk.kernel`,
:mod:`dronego.walk.engine`): it reads only the ``land``, ``importance``, ``elevation``,
``no_fly`` arrays and ``grid.cell_size`` of a field, and an engine walker table's columns."""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Any

import numpy as np

NEIGHBOURS = {
    4: [(-1, 0), (1, 0), (0, -1), (0, 1)],
    8: [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)],
}
NEIGHBOURS[12] = NEIGHBOURS[8] + [(-2, 0), (2, 0), (0, -2), (0, 2)]


@dataclass(frozen=True)
class ReferenceRule:
    """The walk's settings shared by all walkers: neighbour rule ``K``, max flight distance
    ``mfd`` (m), importance ``decay``, ``max_proposals`` before a walker is stalled, gamma
    from the straight distance to home (``radial``) or the distance travelled, and an
    optional ``network`` with its weight ``mix`` in the proposal."""

    K: int
    mfd: float
    decay: float
    max_proposals: int
    radial: bool = False
    network: Any = None
    mix: float = 0.0


def reference_walk(
    land,
    importance,
    elevation,
    cell,
    origin,
    alpha,
    beta,
    rule: ReferenceRule,
    rng: random.Random,
    no_fly=None,
):
    """One walker under ``rule``; returns (outcome, moves, proposals, distance_m, coverage,
    route). A move goes onto land only; with ``no_fly`` (1 on the cells of a no-fly zone,
    which have land 0), a two-cell move over a no-fly cell is not a candidate either.

    With a ``network`` (an object with U, W, b, V, c) and ``mix`` > 0, docs/model.md section 7:
    each proposal is candidate i with probability (1 - mix) / n + mix * net_i, where net is
    the Elman network's softmax over the feasible moves; its inputs per offset of the K rule
    are the walker's importance of the cell (0 if infeasible) and the previous move
    (one-hot), then the row and column offset from home and the distance to home over
    MFD / 2 cells, and s / MFD. The hidden state advances on accepted moves only."""
    K, mfd, decay, max_proposals = rule.K, rule.mfd, rule.decay, rule.max_proposals
    radial, network, mix = rule.radial, rule.network, rule.mix
    height, width = len(land), len(land[0])
    own = {}  # the walker's copy of the importance, for cells it changed

    def feasible(r, c):
        return 0 <= r < height and 0 <= c < width and land[r][c] == 1

    def allowed_move(r, c, dr, dc):
        if not feasible(r + dr, c + dc):
            return False
        two = abs(dr) == 2 or abs(dc) == 2
        return not (two and no_fly is not None and no_fly[r + dr // 2][c + dc // 2] == 1)

    r, c = origin
    s = 0.0
    moves = proposals = 0
    route = [(r, c)]
    seen = {(r, c)}
    hidden = np.zeros(network.U.shape[0]) if network is not None else None
    previous = None
    while True:
        candidates = [
            (r + dr, c + dc, dr, dc) for dr, dc in NEIGHBOURS[K] if allowed_move(r, c, dr, dc)
        ]
        if not candidates:
            return "trapped", moves, proposals, s, _coverage(seen, importance), route
        if proposals >= max_proposals:
            return "stalled", moves, proposals, s, _coverage(seen, importance), route
        proposals += 1
        if network is not None and mix > 0:
            reach = mfd / (2 * cell)
            x = [
                own.get((r + dr, c + dc), importance[r + dr][c + dc])
                if feasible(r + dr, c + dc)
                else 0.0
                for dr, dc in NEIGHBOURS[K]
            ]
            x += [1.0 if (dr, dc) == previous else 0.0 for dr, dc in NEIGHBOURS[K]]
            hr, hc = r - origin[0], c - origin[1]
            x += [hr / reach, hc / reach, math.hypot(hr, hc) / reach, s / mfd]
            new_hidden = np.tanh(network.U @ np.array(x) + network.W @ hidden + network.b)
            logits = network.V @ new_hidden + network.c
            allowed = [k for k, (dr, dc) in enumerate(NEIGHBOURS[K]) if allowed_move(r, c, dr, dc)]
            net = _softmax([logits[k] for k in allowed])
            q = [(1 - mix) / len(candidates) + mix * p for p in net]
            i = _draw(q, rng)
        else:
            i = rng.randrange(len(candidates))
        roads = [own.get((a, b), importance[a][b]) for a, b, _, _ in candidates]
        homes = [-math.hypot(a - origin[0], b - origin[1]) for a, b, _, _ in candidates]
        p_road = _softmax(roads)
        p_home = _softmax(homes)
        d = math.hypot(r - origin[0], c - origin[1]) * cell if radial else s
        gamma = alpha * (d / mfd - beta) ** 3
        f = min(1.0, max(0.0, p_road[i] + gamma * p_home[i]))
        if rng.random() >= f:
            continue  # rejected: stay, no distance
        a, b, dr, dc = candidates[i]
        if hidden is not None:
            hidden, previous = new_hidden, (dr, dc)
        if abs(dr) == 2 or abs(dc) == 2:
            m = (r + dr // 2, c + dc // 2)
            seen.add(m)
            s += math.hypot(cell, elevation[m[0]][m[1]] - elevation[r][c])
            s += math.hypot(cell, elevation[a][b] - elevation[m[0]][m[1]])
        else:
            s += math.sqrt(
                (dr * cell) ** 2 + (dc * cell) ** 2 + (elevation[a][b] - elevation[r][c]) ** 2
            )
        r, c = a, b
        own[(r, c)] = own.get((r, c), importance[r][c]) * decay
        moves += 1
        route.append((r, c))
        seen.add((r, c))
        if (r, c) == tuple(origin):
            # Back on o: a feasible route if s <= MFD, else the battery ran out on the way.
            outcome = "home" if s <= mfd else "exhausted"
            return outcome, moves, proposals, s, _coverage(seen, importance), route
        if s >= mfd:
            return "exhausted", moves, proposals, s, _coverage(seen, importance), route


def _draw(weights, rng):
    """Index drawn with probability proportional to ``weights``."""
    u = rng.random() * sum(weights)
    for i, w in enumerate(weights):
        u -= w
        if u < 0:
            return i
    return len(weights) - 1


def _softmax(values):
    top = max(values)
    weights = [math.exp(v - top) for v in values]
    total = sum(weights)
    return [w / total for w in weights]


def _coverage(cells, importance):
    return float(sum(importance[r][c] for r, c in cells))


def reference_batch(
    field,
    origin,
    K,
    alphas,
    betas,
    mfd,
    decay,
    max_proposals,
    seed,
    radial=False,
    network=None,
    mix=0.0,
):
    """Walkers with the given per-walker alpha and beta; each its own ``random.Random``."""
    land = field.land.tolist()
    no_fly = field.no_fly.tolist() if field.no_fly is not None else None
    importance = field.importance.astype(float).tolist()
    elevation = field.elevation.astype(float).tolist()
    rule = ReferenceRule(K, mfd, decay, max_proposals, radial, network, mix)
    cell = field.grid.cell_size
    out = []
    for i, (alpha, beta) in enumerate(zip(alphas, betas, strict=True)):
        rng = random.Random(seed * 1_000_003 + i)
        out.append(
            reference_walk(
                land, importance, elevation, cell, origin, alpha, beta, rule, rng, no_fly
            )
        )
    return out


def summary(results):
    """Outcome shares and (mean, variance) of coverage, moves and distance."""
    outcomes = [r[0] for r in results]
    cov = np.array([r[4] for r in results])
    moves = np.array([r[1] for r in results])
    dist = np.array([r[3] for r in results])
    proposals = np.array([r[2] for r in results])
    return {
        "n": len(results),
        "shares": {
            o: outcomes.count(o) / len(results) for o in ("home", "exhausted", "trapped", "stalled")
        },
        "coverage": (cov.mean(), cov.var()),
        "moves": (moves.mean(), moves.var()),
        "distance": (dist.mean(), dist.var()),
        "proposals": (proposals.mean(), proposals.var()),
    }


#: Engine table column of each :func:`summary` statistic.
COLUMNS = {
    "coverage": "coverage",
    "moves": "moves",
    "distance": "distance_m",
    "proposals": "proposals",
}


def mean_gaps(table, ref):
    """Per statistic of :func:`summary`: (|engine mean - reference mean|, 4 standard errors of
    that difference) of an engine walker table against a reference summary."""
    gaps = {}
    for key, column in COLUMNS.items():
        mean_ref, var_ref = ref[key]
        values = table[column].to_numpy(float)
        bound = 4 * math.sqrt(var_ref / ref["n"] + values.var() / len(values)) + 1e-9
        gaps[key] = (abs(values.mean() - mean_ref), bound)
    return gaps


def agreement_z(table, ref):
    """z statistic (engine - reference, in standard errors of the difference) of each outcome
    share and of mean coverage, moves, distance and proposals, keyed ``share_<outcome>`` and
    by the :func:`summary` statistic."""
    n_engine, n_ref = len(table), ref["n"]
    z = {}
    for outcome, p_ref in ref["shares"].items():
        p_eng = float((table["outcome"] == outcome).mean())
        pooled = (p_ref + p_eng) / 2
        se = math.sqrt(max(pooled * (1 - pooled), 1e-4) * (1 / n_engine + 1 / n_ref))
        z[f"share_{outcome}"] = (p_eng - p_ref) / se
    for key, column in COLUMNS.items():
        mean_ref, var_ref = ref[key]
        values = table[column].to_numpy(float)
        se = math.sqrt(var_ref / n_ref + values.var() / len(values)) + 1e-9 / 4
        z[key] = (values.mean() - mean_ref) / se
    return z


def assert_agrees(table, ref):
    """Outcome shares and mean coverage, moves, distance and proposals of an engine walker
    table and of a reference summary agree within 4 standard errors; the message gives the
    z statistic of every figure."""
    z = agreement_z(table, ref)
    worst = max(z, key=lambda key: abs(z[key]))
    figures = ", ".join(f"{key} z = {value:+.1f}" for key, value in z.items())
    if abs(z[worst]) > 4:  # raised, not asserted: it holds under ``python -O`` too
        raise AssertionError(
            f"engine and reference differ: {worst} z = {z[worst]:+.1f} ({figures})"
        )
