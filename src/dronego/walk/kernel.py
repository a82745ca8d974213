"""Numba kernel of the biased random walk (docs/model.md section 6), in the direct-sampling form.

At a state (cell c, travelled distance s), let f_j be the clipped acceptance of each
feasible candidate j and F their sum over n candidates. A uniform proposal followed
by acceptance with probability f_j accepts with probability F / n per proposal, so
the number of rejections before the accepted move follows a geometric law with
success probability F / n, and the accepted move is j with probability f_j / F.
Rejections leave the state unchanged, so sampling both directly gives the same
distribution of routes as proposing one by one.

Each walker draws from its own xoshiro256** stream seeded by splitmix64 from
(seed, walker index), so a walker's route depends on nothing else: not the shard,
the thread or the order in which walkers run.

Learned proposals (docs/model.md section 7): with a network and a mixing weight m > 0, the
proposal is q_j = (1 - m) / n + m * net_j instead of 1 / n. A proposal is then accepted
with probability sum_j q_j f_j and the accepted move is j with probability proportional to
q_j f_j; the acceptance step itself is unchanged.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

HOME, EXHAUSTED, TRAPPED, STALLED = 0, 1, 2, 3
OUTCOMES = ("home", "exhausted", "trapped", "stalled")

#: Neighbour offsets (row, col): K4 = edges, K8 = + diagonals, K12 = + two cells along the axes.
OFFSETS = np.array(
    [
        (-1, 0),
        (1, 0),
        (0, -1),
        (0, 1),
        (-1, -1),
        (-1, 1),
        (1, -1),
        (1, 1),
        (-2, 0),
        (2, 0),
        (0, -2),
        (0, 2),
    ],
    dtype=np.int64,
)

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TWO53 = 1.0 / 9007199254740992.0


@njit(cache=True, inline="always")
def _splitmix64(x):
    z = x + _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31)), x + _GOLDEN


@njit(cache=True, inline="always")
def _rotl(x, k):
    return (x << np.uint64(k)) | (x >> np.uint64(64 - k))


@njit(cache=True)
def seed_state(seed, walker, state):
    """Fill ``state`` (4 x uint64) with the xoshiro256** state of (seed, walker)."""
    x = np.uint64(seed) * np.uint64(0x2545F4914F6CDD1D) ^ np.uint64(walker)
    for i in range(4):
        value, x = _splitmix64(x)
        state[i] = value
    if state[0] == 0 and state[1] == 0 and state[2] == 0 and state[3] == 0:
        state[0] = np.uint64(1)


@njit(cache=True, inline="always")
def next_uniform(state):
    """Next double in [0, 1) of a xoshiro256** stream."""
    result = _rotl(state[1] * np.uint64(5), 7) * np.uint64(9)
    t = state[1] << np.uint64(17)
    state[2] ^= state[0]
    state[3] ^= state[1]
    state[1] ^= state[2]
    state[0] ^= state[3]
    state[2] ^= t
    state[3] = _rotl(state[3], 45)
    return float(np.int64(result >> np.uint64(11))) * _TWO53


@njit(cache=True, inline="always")
def next_normal(state):
    """Standard normal draw (Box-Muller, one of the pair)."""
    u1 = 1.0 - next_uniform(state)  # (0, 1]
    u2 = next_uniform(state)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)


@njit(cache=True)
def walker_parameters(seed, walker, lognormal, a_loc, a_scale, b_loc, b_scale):
    """(alpha, beta) of one walker: fixed (``a_loc``, ``b_loc``) or lognormal with the
    underlying normal's mu = loc and sigma = scale, from the walker's stream."""
    state = np.empty(4, dtype=np.uint64)
    seed_state(seed, walker, state)
    z_alpha = next_normal(state)
    z_beta = next_normal(state)
    if lognormal:
        return np.exp(a_loc + a_scale * z_alpha), np.exp(b_loc + b_scale * z_beta)
    return a_loc, b_loc


#: Cells of zero land padded around the grid, so that no neighbour lookup needs a bounds test.
PAD = 2
#: Bits of a walker's per-cell mark: visit count (saturating) and "counted in coverage".
COUNT = np.uint8(127)
SEEN = np.uint8(128)


# The kernel's arguments come in named bundles. numba compiles a namedtuple as a tuple, so a
# bundle costs nothing: its fields reach a jitted callee as separate values, as positional
# arguments would (run_walkers with bundles against the former 38 positional arguments of
# _walk, interleaved on the base 1 benchmark: within 1 % on 1 and 2 threads, uniform and
# learned proposals).


class FieldTables(NamedTuple):
    """The padded, flattened field and its lookup tables (from :func:`_prepare`).

    ``cell_class`` is 0 on infeasible cells and 1 + the index of the cell's importance in
    ``class_values`` otherwise; ``value_table[class * 128 + visits]`` = importance *
    decay^visits and ``road_table`` its exp; ``home_table[cell]`` = exp(-distance to home in
    cells) on feasible cells within reach, else 0. Per offset k (of :data:`OFFSETS`):
    ``step_offsets[k]`` (flat), ``mid_offsets[k]`` (to the middle cell of a two-cell move),
    ``d_row[k]``, ``d_col[k]`` and ``horizontal[k]`` (m). ``origin`` is the padded flat home
    cell and ``width`` the padded width. The fields keep the order of the plain tuple
    :func:`_prepare` returned before (callers may still index it).
    """

    cell_class: np.ndarray
    elevation: np.ndarray
    road_table: np.ndarray
    value_table: np.ndarray
    home_table: np.ndarray
    step_offsets: np.ndarray
    mid_offsets: np.ndarray
    d_row: np.ndarray
    d_col: np.ndarray
    horizontal: np.ndarray
    origin: int
    width: int
    class_values: np.ndarray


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


@njit(cache=True)
def feature_count(n_offsets):
    """Inputs of the network per step: the walker's importance of each candidate, the
    previous move (one-hot), the row and column offset from home and the distance to home
    (in units of the reach MFD / 2) and s / MFD."""
    return 2 * n_offsets + 4


@njit(cache=True, inline="always")
def _features(x, q, marks, tables, n_offsets, prev, dr, dc, s, mfd, reach):
    """Fill ``x`` with the network inputs of the state (cell ``q``, previous move ``prev``
    or -1, offset (``dr``, ``dc``) cells from home, travelled distance ``s`` m)."""
    cell_class = tables.cell_class
    value_table = tables.value_table
    step_offsets = tables.step_offsets
    for k in range(n_offsets):
        qq = np.uint64(q + step_offsets[k])
        x[k] = value_table[
            (np.uint64(cell_class[qq]) << np.uint64(7)) | np.uint64(marks[qq] & COUNT)
        ]
        x[n_offsets + k] = 1.0 if k == prev else 0.0
    x[2 * n_offsets] = dr / reach
    x[2 * n_offsets + 1] = dc / reach
    x[2 * n_offsets + 2] = np.sqrt(float(dr * dr + dc * dc)) / reach
    x[2 * n_offsets + 3] = s / mfd


@njit(cache=True, inline="always")
def _network_step(x, h, h_new, network, feasible, n_offsets, out):
    """One Elman step: h_new = tanh(U x + W h + b) and ``out`` = softmax(V h_new + c) over
    the feasible moves (0 elsewhere)."""
    U, W, b, V, c = network.U, network.W, network.b, network.V, network.c
    hidden = U.shape[0]
    inputs = U.shape[1]
    for i in range(hidden):
        a = b[i]
        for d in range(inputs):
            a += U[i, d] * x[d]
        for j in range(hidden):
            a += W[i, j] * h[j]
        h_new[i] = np.tanh(a)
    top = -np.inf
    for k in range(n_offsets):
        if feasible[k]:
            z = c[k]
            for i in range(hidden):
                z += V[k, i] * h_new[i]
            out[k] = z
            if z > top:
                top = z
    total = 0.0
    for k in range(n_offsets):
        if feasible[k]:
            e = np.exp(out[k] - top)
            out[k] = e
            total += e
        else:
            out[k] = 0.0
    for k in range(n_offsets):
        out[k] /= total


@njit(cache=True, inline="always")
def _step_length(k, q, nq, elevation, mid_offsets, horizontal, cell):
    """3-D length (m) of move ``k`` from padded cell ``q`` to ``nq``; a two-cell move goes
    over the middle cell at constant height above ground."""
    z0 = elevation[np.uint64(q)]
    if k >= 8:
        zm = elevation[np.uint64(q + mid_offsets[k])]
        z1 = elevation[np.uint64(nq)]
        return np.sqrt(cell * cell + (zm - z0) * (zm - z0)) + np.sqrt(
            cell * cell + (z1 - zm) * (z1 - zm)
        )
    dz = elevation[np.uint64(nq)] - z0
    return np.sqrt(horizontal[k] * horizontal[k] + dz * dz)


@njit(cache=True, fastmath=True)
def _walk(w, walker, alpha, beta, tables, params, network, work, out):
    """Walker ``walker`` (global index) with parameters ``alpha``, ``beta`` on the padded,
    flattened field ``tables`` (:class:`FieldTables`), its result written to row ``w`` of
    ``out`` (:class:`WalkOutputs`); see :func:`run_walkers`.

    ``work.marks`` holds, per cell, this walker's visit count (low 7 bits, saturating at
    127) and whether the cell counts in its coverage (bit 7); it is all zero on entry and is
    left so.

    With ``network.mix`` > 0 the proposal mixes uniform and the Elman network whose inputs
    are :func:`_features` (``value_table[class * 128 + visits]`` = the walker's importance of
    a cell); ``work.scratch`` and ``work.feasible`` are its work arrays.
    """
    cell_class = tables.cell_class
    class_values = tables.class_values
    road_table = tables.road_table
    home_table = tables.home_table
    elevation = tables.elevation
    origin = tables.origin
    step_offsets = tables.step_offsets
    mid_offsets = tables.mid_offsets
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
            _features(net_x, q, marks, tables, n_offsets, prev, dr_home, dc_home, s, mfd, reach)
            for j in range(n_offsets):
                feasible[j] = p_road[j] > 0.0
            _network_step(net_x, h, h_new, network, feasible, n_offsets, proposal)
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
        step = _step_length(uk, q, nq, elevation, mid_offsets, horizontal, cell)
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
def _prepare(land, road_class, class_values, elevation, cell, origin_row, origin_col, mfd, decay):
    """The padded, flattened field and the lookup tables of the kernel, as
    :class:`FieldTables`."""
    height, width = land.shape
    wp = width + 2 * PAD
    cells = (height + 2 * PAD) * wp
    class_p = np.zeros(cells, dtype=np.uint8)
    elev_p = np.zeros(cells, dtype=np.float32)
    for r in prange(height):
        for c in range(width):
            qq = (r + PAD) * wp + c + PAD
            if land[r, c] == 1:
                class_p[qq] = road_class[r, c] + 1
            elev_p[qq] = elevation[r, c]
    # value_table[class * 128 + visits] = importance * decay^visits, road_table = its exp.
    value_table = np.zeros((class_values.shape[0] + 1) * 128)
    road_table = np.zeros((class_values.shape[0] + 1) * 128)
    for i in range(class_values.shape[0]):
        for v in range(128):
            value_table[(i + 1) * 128 + v] = class_values[i] * decay**v
            road_table[(i + 1) * 128 + v] = np.exp(class_values[i] * decay**v)
    # A walker stops once s >= mfd, and its straight distance from home never exceeds s, so
    # every candidate lies within mfd / cell + 2 cells of home.
    radius = int(np.ceil(mfd / cell)) + 3
    side = radius + 1
    ring = np.empty(side * side)  # ring[|dr| * side + |dc|] = exp(-sqrt(dr^2 + dc^2))
    for i in prange(side):
        for j in range(side):
            ring[i * side + j] = np.exp(-np.sqrt(float(i * i + j * j)))
    # home_table[cell] = exp(-distance to home in cells) on feasible cells within reach, else 0.
    home_table = np.zeros(cells)
    for r in prange(max(0, origin_row - radius), min(height, origin_row + radius + 1)):
        for c in range(max(0, origin_col - radius), min(width, origin_col + radius + 1)):
            qq = (r + PAD) * wp + c + PAD
            if class_p[qq] != 0:
                home_table[qq] = ring[abs(r - origin_row) * side + abs(c - origin_col)]
    step_offsets = np.empty(12, dtype=np.int64)
    mid_offsets = np.empty(12, dtype=np.int64)
    d_row = np.empty(12, dtype=np.int64)
    d_col = np.empty(12, dtype=np.int64)
    horizontal = np.empty(12)
    for k in range(12):
        d_row[k] = OFFSETS[k, 0]
        d_col[k] = OFFSETS[k, 1]
        step_offsets[k] = d_row[k] * wp + d_col[k]
        mid_offsets[k] = (d_row[k] // 2) * wp + d_col[k] // 2
        horizontal[k] = cell * np.sqrt(float(d_row[k] * d_row[k] + d_col[k] * d_col[k]))
    origin = (origin_row + PAD) * wp + origin_col + PAD
    return FieldTables(
        cell_class=class_p,
        elevation=elev_p,
        road_table=road_table,
        value_table=value_table,
        home_table=home_table,
        step_offsets=step_offsets,
        mid_offsets=mid_offsets,
        d_row=d_row,
        d_col=d_col,
        horizontal=horizontal,
        origin=origin,
        width=wp,
        class_values=class_values,
    )


@njit(cache=True, parallel=True)
def _run_chunks(walkers, alphas, betas, tables, params, network, out, n_chunks):
    """Walk ``walkers`` in ``n_chunks`` parallel chunks, each with its own work arrays.

    The bundles are arguments here, not results of a call: numba's parallel loops rebuild a
    namedtuple from its fields and find its class only through an argument or a constructor
    call (a namedtuple returned by :func:`_prepare` fails to compile in a ``prange`` body).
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
def run_walkers(
    land,
    road_class,
    class_values,
    elevation,
    cell,
    origin_row,
    origin_col,
    n_offsets,
    walkers,
    seed,
    alphas,
    betas,
    mfd,
    decay,
    radial,
    max_proposals,
    max_length,
    n_chunks,
    net_U,
    net_W,
    net_b,
    net_V,
    net_c,
    mix,
):
    """Simulate ``walkers`` (global indices) from cell (``origin_row``, ``origin_col``).

    ``land``, ``road_class`` (index of each cell's importance in ``class_values``, at most
    254 distinct values) and ``elevation`` are 2-D arrays of the field. ``net_*`` are the
    Elman network's weights and ``mix`` its weight in the proposal (0: uniform proposals;
    the network is then not used and may have zero size). Returns outcome (int8 codes of
    :data:`OUTCOMES`), accepted moves, proposals, distance (m), coverage, route lengths and
    the routes: an (n, max_length) int32 array of flat cell indices (row * width + col), of
    which the first ``length`` entries count; as :class:`WalkOutputs`.
    """
    width = land.shape[1]
    tables = _prepare(
        land, road_class, class_values, elevation, cell, origin_row, origin_col, mfd, decay
    )
    params = WalkParams(
        seed=seed,
        n_offsets=n_offsets,
        cell=cell,
        mfd=mfd,
        radial=radial,
        max_proposals=max_proposals,
    )
    network = NetworkWeights(U=net_U, W=net_W, b=net_b, V=net_V, c=net_c, mix=mix)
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
    for i in prange(n):
        for j in range(length[i]):
            qq = routes[i, j]
            routes[i, j] = (qq // wp - PAD) * width + (qq % wp - PAD)
    return out


@njit(cache=True)
def replay_routes(
    land,
    road_class,
    class_values,
    elevation,
    cell,
    origin_row,
    origin_col,
    n_offsets,
    mfd,
    decay,
    offsets,
    cells,
):
    """The network's training data of routes (CSR ``offsets`` into ``cells``, flat indices
    row * width + col, origin first): the inputs :func:`_features` gives at every state a
    walker passed through, the feasible moves there and the move it made.

    Returns (inputs (steps, features), feasible (steps, n_offsets) bool, move (steps,) int64,
    step offsets (CSR per route), distance (m) of each route recomputed). A jump that is not
    one of the K moves raises ValueError.
    """
    width = land.shape[1]
    tables = _prepare(
        land, road_class, class_values, elevation, cell, origin_row, origin_col, mfd, decay
    )
    class_p, elev_p = tables.cell_class, tables.elevation
    step_offsets, mid_offsets = tables.step_offsets, tables.mid_offsets
    d_row, d_col, horizontal = tables.d_row, tables.d_col, tables.horizontal
    origin, wp = tables.origin, tables.width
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
            if k < 0 or class_p[padded[j + 1]] == 0:
                raise ValueError("a route makes a move that is not one of the K moves")
            _features(inputs[t], q, marks, tables, n_offsets, prev, dr, dc, s, mfd, reach)
            for m in range(n_offsets):
                feasible[t, m] = class_p[q + step_offsets[m]] != 0
            moves[t] = k
            t += 1
            nq = padded[j + 1]
            s += _step_length(k, q, nq, elev_p, mid_offsets, horizontal, cell)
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


@njit(cache=True, parallel=True)
def draw_parameters(walkers, seed, lognormal, a_loc, a_scale, b_loc, b_scale):
    """alpha and beta of every walker (see :func:`walker_parameters`)."""
    n = walkers.shape[0]
    alphas = np.empty(n)
    betas = np.empty(n)
    for i in prange(n):
        alphas[i], betas[i] = walker_parameters(
            seed, walkers[i], lognormal, a_loc, a_scale, b_loc, b_scale
        )
    return alphas, betas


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
