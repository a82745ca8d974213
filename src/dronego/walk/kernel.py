"""Numba kernel of the biased random walk (docs/model.md section 6), in the direct-sampling form.

At a state (cell c, travelled distance s), let f_j be the clipped acceptance of each
feasible candidate j and F their sum over n candidates. A uniform proposal followed
by acceptance with probability f_j accepts with probability F / n per proposal, so
the number of rejections before the accepted move follows a geometric law with
success probability F / n, and the accepted move is j with probability f_j / F.
Rejections leave the state unchanged, so sampling both directly gives the same
distribution of routes as proposing one by one.

Each walker draws from its own random stream (:mod:`dronego.walk.rng`), so a walker's route
depends on nothing else: not the shard, the thread or the order in which walkers run.

Learned proposals (docs/model.md section 7): with a network and a mixing weight m > 0, the
proposal is q_j = (1 - m) / n + m * net_j instead of 1 / n. A proposal is then accepted
with probability sum_j q_j f_j and the accepted move is j with probability proportional to
q_j f_j; the acceptance step itself is unchanged.

The walk runs on the padded lattice of :mod:`dronego.walk.lattice`
(:func:`~dronego.walk.lattice.prepare_tables`); the per-state helpers are in
:mod:`dronego.walk.steps`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from dronego.walk.lattice import COUNT, PAD, SEEN
from dronego.walk.rng import next_normal, next_uniform, seed_state
from dronego.walk.steps import feature_count, features, network_step, step_length

HOME, EXHAUSTED, TRAPPED, STALLED = 0, 1, 2, 3
OUTCOMES = ("home", "exhausted", "trapped", "stalled")


class WalkParams(NamedTuple):
    """Settings shared by all walkers of a run (alpha and beta are per walker)."""

    seed: int
    n_offsets: int
    cell: float
    mfd: float
    radial: bool
    max_proposals: int


class NetworkWeights(NamedTuple):
    """The Elman network (h = tanh(U x + W h + b), softmax(V h + c)) and its weight ``mix``
    in the proposal; with ``mix`` = 0 the network is not used and may have zero size."""

    U: np.ndarray
    W: np.ndarray
    b: np.ndarray
    V: np.ndarray
    c: np.ndarray
    mix: float


class WorkArrays(NamedTuple):
    """Work arrays of one chunk of walkers: ``marks`` (per padded cell, see :func:`_walk`),
    ``scratch`` (network inputs + 2 hidden + 12 floats) and ``feasible`` (12 bools)."""

    marks: np.ndarray
    scratch: np.ndarray
    feasible: np.ndarray


class WalkOutputs(NamedTuple):
    """Per walker: outcome (int8 codes of :data:`OUTCOMES`), accepted moves, proposals,
    distance (m), coverage, route length and the route (row of ``routes``, padded flat
    indices in the kernel, row * width + col once :func:`run_walkers` returns)."""

    outcome: np.ndarray
    moves: np.ndarray
    proposals: np.ndarray
    distance: np.ndarray
    coverage: np.ndarray
    length: np.ndarray
    routes: np.ndarray


@njit(cache=True, fastmath=True)
def _walk(w, walker, alpha, beta, tables, params, network, work, out):
    """Walker ``walker`` (global index) with parameters ``alpha``, ``beta`` on the padded,
    flattened field ``tables`` (:class:`~dronego.walk.lattice.FieldTables`), its result
    written to row ``w`` of ``out`` (:class:`WalkOutputs`); see :func:`run_walkers`.

    ``work.marks`` holds, per cell, this walker's visit count (low 7 bits, saturating at
    127) and whether the cell counts in its coverage (bit 7); it is all zero on entry and is
    left so.

    With ``network.mix`` > 0 the proposal mixes uniform and the Elman network whose inputs
    are :func:`~dronego.walk.steps.features` (``value_table[class * 128 + visits]`` = the
    walker's importance of a cell); ``work.scratch`` and ``work.feasible`` are its work
    arrays.
    """
    cell_class = tables.cell_class
    class_values = tables.class_values
    road_table = tables.road_table
    home_table = tables.home_table
    elevation = tables.elevation
    origin = tables.origin
    step_offsets = tables.step_offsets
    mid_offsets = tables.mid_offsets
    closed = tables.closed
    any_closed = tables.any_closed
    d_row = tables.d_row
    d_col = tables.d_col
    horizontal = tables.horizontal
    seed = params.seed
    n_offsets = params.n_offsets
    cell = params.cell
    mfd = params.mfd
    radial = params.radial
    max_proposals = params.max_proposals
    net_U = network.U
    mix = network.mix
    scratch = work.scratch
    feasible = work.feasible
    marks = work.marks
    route = out.routes[w]
    state = np.empty(4, dtype=np.uint64)
    seed_state(seed, walker, state)
    next_normal(state)  # the two draws that set alpha and beta (walker_parameters)
    next_normal(state)
    f = np.empty(12)
    p_road = np.empty(12)
    p_home = np.empty(12)
    learned = mix > 0.0
    hidden = net_U.shape[0]
    # Network state and inputs live in the chunk's scratch arrays (no allocation per walker).
    net_x = scratch[: net_U.shape[1]]
    h = scratch[net_U.shape[1] : net_U.shape[1] + hidden]
    h_new = scratch[net_U.shape[1] + hidden : net_U.shape[1] + 2 * hidden]
    proposal = scratch[net_U.shape[1] + 2 * hidden :]
    if learned:
        h[:] = 0.0
    reach = mfd / (2.0 * cell)
    prev = -1
    q = origin
    dr_home = 0  # row and column offsets from home
    dc_home = 0
    s = 0.0
    moves = 0
    proposals = 0
    route[0] = q
    length = 1
    marks[q] = SEEN
    coverage = class_values[cell_class[q] - 1]
    outcome = STALLED
    while True:
        n = 0
        road_sum = 0.0
        home_sum = 0.0
        # Every offset is evaluated, infeasible ones with weight 0 (branch-free). Softmax terms
        # come from tables: road_table[class * 128 + visits] = exp(importance * decay^visits) and
        # home_table[cell] = exp(-distance to home in cells), both 0 on infeasible cells.
        # Softmax is invariant to a common factor and both tables stay far from overflow and
        # underflow (walkers never get more than ``radius`` cells from home), so no shift is
        # needed.
        # Unsigned indices spare numba's negative-index wraparound (all indices here are >= 0).
        for k in range(np.uint64(n_offsets)):
            qq = np.uint64(q + step_offsets[k])
            kind = cell_class[qq]
            rv = road_table[(np.uint64(kind) << np.uint64(7)) | np.uint64(marks[qq] & COUNT)]
            hv = home_table[qq]
            if any_closed and k >= 8 and closed[np.uint64(q + mid_offsets[k])] != 0:
                kind = 0  # a two-cell move over a no-fly cell: infeasible
                rv = 0.0
                hv = 0.0
            p_road[k] = rv
            p_home[k] = hv
            road_sum += rv
            home_sum += hv
            n += kind != 0
        if n == 0:
            outcome = TRAPPED
            break
        if radial:
            ratio = np.sqrt(float(dr_home * dr_home + dc_home * dc_home)) * cell / mfd
        else:
            ratio = s / mfd
        x = ratio - beta
        gamma = alpha * x * x * x
        # f_j = clip(p_road_j + gamma p_home_j, 0, 1) = w_j / road_sum with
        # w_j = clip(road_j + c home_j, 0, road_sum), c = gamma road_sum / home_sum; infeasible
        # offsets have road_j = home_j = 0, so w_j = 0.
        c_home = gamma * road_sum / home_sum
        total = 0.0
        for j in range(np.uint64(n_offsets)):
            value = min(road_sum, max(0.0, p_road[j] + c_home * p_home[j]))
            f[j] = value
            total += value
        if total <= 0.0:
            proposals = max_proposals
            outcome = STALLED
            break
        if learned:
            features(net_x, q, marks, tables, n_offsets, prev, dr_home, dc_home, s, mfd, reach)
            for j in range(n_offsets):
                feasible[j] = p_road[j] > 0.0
            network_step(net_x, h, h_new, network, feasible, n_offsets, proposal)
            # P(accept j) = q_j f_j with q_j = (1 - mix) / n + mix net_j.
            total = 0.0
            for j in range(n_offsets):
                if feasible[j]:
                    f[j] *= (1.0 - mix) / n + mix * proposal[j]
                total += f[j]
            if total <= 0.0:
                proposals = max_proposals
                outcome = STALLED
                break
            p = total / road_sum
        else:
            p = total / (n * road_sum)
        failures = 0
        if p < 1.0:
            u = 1.0 - next_uniform(state)  # (0, 1]
            failures = int(np.log(u) / np.log1p(-p))
        if proposals + failures + 1 > max_proposals:
            proposals = max_proposals
            outcome = STALLED
            break
        proposals += failures + 1
        target = next_uniform(state) * total
        chosen = -1
        acc = 0.0
        for j in range(n_offsets):
            acc += f[np.uint64(j)]
            if target < acc:
                chosen = j
                break
        if chosen < 0:  # rounding: the last candidate with f > 0
            for j in range(n_offsets):
                if f[j] > 0.0:
                    chosen = j
        k = chosen
        uk = np.uint64(k)
        nq = q + step_offsets[uk]
        step = step_length(uk, q, nq, elevation, mid_offsets, horizontal, cell)
        if k >= 8:  # two cells along an axis: the middle cell is overflown and filmed
            mq = np.uint64(q + mid_offsets[uk])
            if marks[mq] & SEEN == 0:
                marks[mq] |= SEEN
                if cell_class[mq] != 0:
                    coverage += class_values[np.uint64(cell_class[mq] - 1)]
        if learned:
            h[:] = h_new
            prev = k
        q = nq
        dr_home += d_row[uk]
        dc_home += d_col[uk]
        s += step
        moves += 1
        uq = np.uint64(q)
        mark = marks[uq]
        if mark & SEEN == 0:
            coverage += class_values[np.uint64(cell_class[uq] - 1)]  # feasible: class >= 1
        if mark & COUNT < COUNT:
            mark += 1
        marks[uq] = mark | SEEN
        route[np.uint64(length)] = q
        length += 1
        # docs/model.md section 6 step 7: home with s <= mfd is a feasible route; back home
        # with s > mfd the battery ran out on the way, so that walker is exhausted like one
        # at s >= mfd anywhere else (it meets the test below).
        if q == origin and s <= mfd:
            outcome = HOME
            break
        if s >= mfd or length >= route.shape[0]:  # the second never happens before the first
            outcome = EXHAUSTED
            break
    marks[np.uint64(route[0])] = 0
    for i in range(1, length):
        marks[np.uint64(route[i])] = 0
        if n_offsets > 8:
            jump = route[i] - route[i - 1]
            for k in range(8, n_offsets):  # the cell overflown by a two-cell move
                if jump == step_offsets[k]:
                    marks[np.uint64(route[i - 1] + mid_offsets[k])] = 0
    out.outcome[w] = outcome
    out.moves[w] = moves
    out.proposals[w] = proposals
    out.distance[w] = s
    out.coverage[w] = coverage
    out.length[w] = length


@njit(cache=True, parallel=True)
def _run_chunks(walkers, alphas, betas, tables, params, network, out, n_chunks):
    """Walk ``walkers`` in ``n_chunks`` parallel chunks, each with its own work arrays.

    The bundles are arguments here, not results of a call: numba's parallel loops rebuild a
    namedtuple from its fields and find its class only through an argument or a constructor
    call (a namedtuple returned by :func:`~dronego.walk.lattice.prepare_tables` fails to
    compile in a ``prange`` body).
    """
    n = walkers.shape[0]
    cells = tables.cell_class.shape[0]
    scratch_size = network.U.shape[1] + 2 * network.U.shape[0] + 12
    chunk = (n + n_chunks - 1) // n_chunks
    for b in prange(n_chunks):
        work = WorkArrays(
            marks=np.zeros(cells, dtype=np.uint8),
            scratch=np.empty(scratch_size),
            feasible=np.empty(12, dtype=np.bool_),
        )
        start = b * chunk
        stop = min(n, start + chunk)
        for w in range(start, stop):
            _walk(w, walkers[w], alphas[w], betas[w], tables, params, network, work, out)


@njit(cache=True, parallel=True)
def run_walkers(tables, params, network, walkers, alphas, betas, max_length, n_chunks):
    """Simulate ``walkers`` (global indices, with their ``alphas`` and ``betas``) on the
    lattice ``tables`` (:class:`~dronego.walk.lattice.FieldTables`, from the walk's origin)
    with the shared ``params`` (:class:`WalkParams`) and ``network``
    (:class:`NetworkWeights`; ``mix`` = 0: uniform proposals), in ``n_chunks`` parallel
    chunks.

    Returns outcome (int8 codes of :data:`OUTCOMES`), accepted moves, proposals, distance
    (m), coverage, route lengths and the routes: an (n, ``max_length``) int32 array of flat
    cell indices of the field (row * width + col), of which the first ``length`` entries
    count; as :class:`WalkOutputs`.
    """
    n = walkers.shape[0]
    out = WalkOutputs(
        outcome=np.empty(n, dtype=np.int8),
        moves=np.empty(n, dtype=np.int32),
        proposals=np.empty(n, dtype=np.int64),
        distance=np.empty(n, dtype=np.float64),
        coverage=np.empty(n, dtype=np.float64),
        length=np.empty(n, dtype=np.int32),
        routes=np.empty((n, max_length), dtype=np.int32),
    )
    _run_chunks(walkers, alphas, betas, tables, params, network, out, n_chunks)
    # Padded flat indices back to row * width + col.
    routes = out.routes
    length = out.length
    wp = tables.width
    width = wp - 2 * PAD
    for i in prange(n):
        for j in range(length[i]):
            qq = routes[i, j]
            routes[i, j] = (qq // wp - PAD) * width + (qq % wp - PAD)
    return out


@njit(cache=True)
def replay_routes(tables, params, offsets, cells):
    """The network's training data of routes (CSR ``offsets`` into ``cells``, flat indices
    row * width + col, origin first) on the lattice ``tables`` (from the routes' origin)
    with ``params`` (:class:`WalkParams`; its seed, radial and max_proposals are not used):
    the inputs :func:`~dronego.walk.steps.features` gives at every state a walker passed
    through, the feasible moves there and the move it made.

    Returns (inputs (steps, features), feasible (steps, n_offsets) bool, move (steps,) int64,
    step offsets (CSR per route), distance (m) of each route recomputed). A jump that is not
    one of the K moves (or a two-cell move over a no-fly cell) raises ValueError.
    """
    n_offsets = params.n_offsets
    cell = params.cell
    mfd = params.mfd
    class_p, elev_p = tables.cell_class, tables.elevation
    step_offsets, mid_offsets = tables.step_offsets, tables.mid_offsets
    closed = tables.closed
    d_row, d_col, horizontal = tables.d_row, tables.d_col, tables.horizontal
    origin, wp = tables.origin, tables.width
    width = wp - 2 * PAD
    n_routes = offsets.shape[0] - 1
    steps = 0
    for i in range(n_routes):
        steps += max(0, offsets[i + 1] - offsets[i] - 1)
    inputs = np.zeros((steps, feature_count(n_offsets)))
    feasible = np.zeros((steps, n_offsets), dtype=np.bool_)
    moves = np.empty(steps, dtype=np.int64)
    step_index = np.zeros(n_routes + 1, dtype=np.int64)
    distance = np.zeros(n_routes)
    marks = np.zeros(class_p.shape[0], dtype=np.uint8)
    reach = mfd / (2.0 * cell)
    t = 0
    for i in range(n_routes):
        route = cells[offsets[i] : offsets[i + 1]]
        padded = np.empty(route.shape[0], dtype=np.int64)
        for j in range(route.shape[0]):
            padded[j] = (route[j] // width + PAD) * wp + route[j] % width + PAD
        if padded.shape[0] > 0 and padded[0] != origin:
            raise ValueError("a route does not start at the origin")
        dr = 0
        dc = 0
        s = 0.0
        prev = -1
        for j in range(padded.shape[0] - 1):
            q = padded[j]
            jump = padded[j + 1] - q
            k = -1
            for m in range(n_offsets):
                if step_offsets[m] == jump:
                    k = m
            if k < 0 or class_p[padded[j + 1]] == 0 or (k >= 8 and closed[q + mid_offsets[k]]):
                raise ValueError("a route makes a move that is not one of the K moves")
            features(inputs[t], q, marks, tables, n_offsets, prev, dr, dc, s, mfd, reach)
            for m in range(n_offsets):
                feasible[t, m] = class_p[q + step_offsets[m]] != 0 and not (
                    m >= 8 and closed[q + mid_offsets[m]] != 0
                )
            moves[t] = k
            t += 1
            nq = padded[j + 1]
            s += step_length(k, q, nq, elev_p, mid_offsets, horizontal, cell)
            dr += d_row[k]
            dc += d_col[k]
            if marks[nq] & COUNT < COUNT:
                marks[nq] += 1
            prev = k
        for j in range(padded.shape[0]):
            marks[padded[j]] = 0
        distance[i] = s
        step_index[i + 1] = t
    return inputs, feasible, moves, step_index, distance


@njit(cache=True)
def compact_routes(routes, lengths):
    """CSR form of the routes: (offsets, cells) with cells[offsets[i]:offsets[i + 1]] the
    first ``lengths[i]`` entries of ``routes[i]``."""
    n = lengths.shape[0]
    offsets = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        offsets[i + 1] = offsets[i] + lengths[i]
    cells = np.empty(offsets[n], dtype=np.int32)
    for i in range(n):
        cells[offsets[i] : offsets[i + 1]] = routes[i, : lengths[i]]
    return offsets, cells


@njit(cache=True)
def importance_classes(importance, land, max_classes):
    """Distinct importance values of the land cells (sorted, float64) and each cell's index
    into them (uint8; 0 on sea). More than ``max_classes`` values: returns no values."""
    values = np.empty(max_classes + 1)
    count = 0
    height, width = land.shape
    for r in range(height):
        for c in range(width):
            if land[r, c] != 1:
                continue
            v = float(importance[r, c])
            found = False
            for i in range(count):
                if values[i] == v:
                    found = True
                    break
            if not found:
                if count == max_classes:
                    return np.empty(0), np.zeros((0, 0), dtype=np.uint8)
                values[count] = v
                count += 1
    values = np.sort(values[:count])
    index = np.zeros((height, width), dtype=np.uint8)
    for r in range(height):
        for c in range(width):
            if land[r, c] == 1:
                v = float(importance[r, c])
                for i in range(count):
                    if values[i] == v:
                        index[r, c] = i
                        break
    return values, index
