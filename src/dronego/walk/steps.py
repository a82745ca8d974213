"""What the walk kernel computes at one state: the network's inputs, one step of the Elman
network and the 3-D length of a move (docs/model.md sections 6 and 7).

The functions work on the padded flat lattice of :mod:`dronego.walk.lattice` and are
inlined into the walk (:mod:`dronego.walk.kernel`) and its replay.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from dronego.walk.lattice import COUNT


@njit(cache=True)
def feature_count(n_offsets):
    """Inputs of the network per step: the walker's importance of each candidate, the
    previous move (one-hot), the row and column offset from home and the distance to home
    (in units of the reach MFD / 2) and s / MFD."""
    return 2 * n_offsets + 4


@njit(cache=True, inline="always")
def features(x, q, marks, tables, n_offsets, prev, dr, dc, s, mfd, reach):
    """Fill ``x`` with the network inputs of the state (cell ``q``, previous move ``prev``
    or -1, offset (``dr``, ``dc``) cells from home, travelled distance ``s`` m), on the
    lattice ``tables`` (:class:`~dronego.walk.lattice.FieldTables`) with the walker's
    ``marks``; ``reach`` is MFD / 2 in cells."""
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
def network_step(x, h, h_new, network, feasible, n_offsets, out):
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
def step_length(k, q, nq, elevation, mid_offsets, horizontal, cell):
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
