"""Filling a shipping container: drone boxes first, then medical packages in the demand proportion.

docs/model.md section 5, "Container filling". A constructive guillotine block-building
heuristic: the free space is kept as disjoint cuboids; drone boxes are placed
as compact blocks from the front wall; each free cuboid is then cut into slabs
along its longest axis, one slab per package type, the type whose stock is
furthest behind its daily demand (in days) getting the next layer; the strips a
slab leaves are filled the same way. A last pass on a 1-inch occupancy grid then
places single packages wherever one still fits (across the guillotine cuts), again
the type furthest behind first, until no package of a demanded type fits anywhere.
Sizes in inches.
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from dronego.errors import InputDataError
from dronego.fleet.packing import Placement, rotations

Cuboid = tuple[int, int, int, int, int, int]  # x, y, z, lx, ly, lz


@dataclass(frozen=True)
class Block(Placement):
    """``nx * ny * nz`` identical boxes ``name`` of ``kind`` ("drone" or "package"): the
    placement of the first box (corner (x, y, z), edges (dx, dy, dz)) repeated along the
    axes."""

    kind: str
    nx: int = 1
    ny: int = 1
    nz: int = 1

    @property
    def count(self) -> int:
        return self.nx * self.ny * self.nz

    @property
    def size(self) -> tuple[int, int, int]:
        return (self.dx * self.nx, self.dy * self.ny, self.dz * self.nz)

    def items(self) -> list[tuple[str, str, int, int, int, int, int, int]]:
        """Every box of the block: (name, kind, x, y, z, dx, dy, dz)."""
        return [
            (
                self.name,
                self.kind,
                self.x + i * self.dx,
                self.y + j * self.dy,
                self.z + k * self.dz,
                self.dx,
                self.dy,
                self.dz,
            )
            for i in range(self.nx)
            for j in range(self.ny)
            for k in range(self.nz)
        ]


@dataclass
class ContainerPacking:
    """Result of :func:`pack_container`."""

    container: tuple[int, int, int]
    blocks: list[Block] = field(default_factory=list)
    unplaced: list[str] = field(default_factory=list)

    def items(self) -> pd.DataFrame:
        """One row per box: name, kind, x, y, z (corner, in) and dx, dy, dz (edges, in)."""
        rows = [item for block in self.blocks for item in block.items()]
        return pd.DataFrame(rows, columns=["name", "kind", "x", "y", "z", "dx", "dy", "dz"])

    def counts(self, kind: str | None = None) -> dict[str, int]:
        """Number of boxes per name (optionally of one kind)."""
        out: dict[str, int] = {}
        for b in self.blocks:
            if kind is None or b.kind == kind:
                out[b.name] = out.get(b.name, 0) + b.count
        return out

    def packed_volume(self) -> int:
        """Volume of all boxes (cubic inches)."""
        return sum(b.dx * b.dy * b.dz * b.count for b in self.blocks)

    def fill_ratio(self) -> float:
        """Packed volume / container volume."""
        return self.packed_volume() / math.prod(self.container)


def passes_door(dims: Sequence[float], door: Sequence[float]) -> bool:
    """Whether a box can pass a door of (width, height) in some rotation."""
    small = sorted(dims)[:2]
    opening = sorted(door)
    return small[0] <= opening[0] and small[1] <= opening[1]


def _split(space: Cuboid, size: Sequence[int]) -> list[Cuboid]:
    """Guillotine residuals of ``space`` after a block of ``size`` at its corner."""
    x, y, z, lx, ly, lz = space
    bx, by, bz = size
    out = [
        (x + bx, y, z, lx - bx, ly, lz),
        (x, y + by, z, bx, ly - by, lz),
        (x, y, z + bz, bx, by, lz - bz),
    ]
    return [c for c in out if c[3] > 0 and c[4] > 0 and c[5] > 0]


def _drone_block(space: Cuboid, dims: Sequence[int], count: int):
    """The most compact exact grid (orientation, nx, ny, nz) of ``count`` boxes in ``space``,
    preferring the shortest extent along the container length (x)."""
    best = None
    for r in rotations(dims):
        for nx in range(1, count + 1):
            if count % nx:
                continue
            for ny in range(1, count // nx + 1):
                if (count // nx) % ny:
                    continue
                nz = count // nx // ny
                size = (r[0] * nx, r[1] * ny, r[2] * nz)
                if all(size[a] <= space[3 + a] for a in range(3)):
                    key = (size[0], -size[1] * size[2])
                    if best is None or key < best[0]:
                        best = (key, r, (nx, ny, nz))
    return best


def _best_orientation(space: Cuboid, dims: Sequence[int], axis: int):
    """Rotation of a box filling the cross-section of ``space`` normal to ``axis`` best:
    (fill fraction, rotation, per-layer counts along the two other axes)."""
    others = [a for a in range(3) if a != axis]
    best = None
    for r in rotations(dims):
        if r[axis] > space[3 + axis]:
            continue
        nb = space[3 + others[0]] // r[others[0]]
        nc = space[3 + others[1]] // r[others[1]]
        if nb == 0 or nc == 0:
            continue
        fraction = (
            nb * nc * r[0] * r[1] * r[2] / (r[axis] * space[3 + others[0]] * space[3 + others[1]])
        )
        key = (fraction, -r[axis])
        if best is None or key > best[0]:
            best = (key, r, nb, nc)
    return None if best is None else (best[0][0], best[1], best[2], best[3])


def _corners_free(free: np.ndarray, dims: Sequence[int]) -> np.ndarray:
    """Boolean array of the corners (x, y, z) at which a box of edges ``dims`` lies wholly in
    the ``True`` cells of ``free`` (a 1-inch occupancy grid); empty when it cannot fit."""
    out = free
    for axis, n in enumerate(dims):
        if n > out.shape[axis]:
            return np.zeros((0, 0, 0), bool)
        cum = np.cumsum(out, axis=axis, dtype=np.int32)
        pad = [(0, 0)] * 3
        pad[axis] = (1, 0)
        cum = np.pad(cum, pad)
        hi = [slice(None)] * 3
        lo = [slice(None)] * 3
        hi[axis], lo[axis] = slice(n, None), slice(0, -n)
        out = (cum[tuple(hi)] - cum[tuple(lo)]) == n
    return out


def _fill_gaps(
    result: ContainerPacking,
    packages: Mapping[str, Sequence[int]],
    wanted: Mapping[str, float],
    stock: dict[str, int],
) -> None:
    """Place single packages wherever one still fits in the empty space of ``result`` (any
    rotation, corner nearest the origin), the type furthest behind its daily demand (in
    days) first, until none of the ``wanted`` types fits anywhere."""
    free = np.ones(result.container, bool)
    for b in result.blocks:
        sx, sy, sz = b.size
        free[b.x : b.x + sx, b.y : b.y + sy, b.z : b.z + sz] = False
    corners = {(n, r): _corners_free(free, r) for n in wanted for r in rotations(packages[n])}
    while True:
        fitting = sorted({n for (n, _), c in corners.items() if c.any()})
        if not fitting:
            return
        name = min(fitting, key=lambda n: (stock[n] / wanted[n], n))
        r, c = next((r, c) for (n, r), c in corners.items() if n == name and c.any())
        x, y, z = (int(v) for v in np.unravel_index(int(np.argmax(c)), c.shape))
        result.blocks.append(Block(name, x, y, z, *r, kind="package"))
        stock[name] += 1
        for (_, q), other in corners.items():  # corners whose box would overlap the new one
            other[
                max(0, x - q[0] + 1) : x + r[0],
                max(0, y - q[1] + 1) : y + r[1],
                max(0, z - q[2] + 1) : z + r[2],
            ] = False


def pack_container(
    container: Sequence[int],
    drones: Sequence[tuple[str, Sequence[int], int]],
    packages: Mapping[str, Sequence[int]],
    demand: Mapping[str, float],
    door: Sequence[int] | None = None,
) -> ContainerPacking:
    """Pack ``drones`` (name, box edges, count) and then ``packages`` (name -> edges) in the
    proportion ``demand`` (name -> packages per day; types with 0 are left out) into
    ``container`` (length, width, height in inches) until no package fits.

    Each layer of a slab, and each package of the last pass, goes to the type furthest
    behind its demand in days (count / daily demand) among those that fit there; so when
    the package types have the same size, every type's days exceed the lowest by at most
    one of its layers. When it returns, no package of a demanded type fits anywhere in the
    empty space.

    Raises :class:`InputDataError` when a box cannot pass the ``door`` (width, height).
    """
    size = tuple(int(v) for v in container)
    result = ContainerPacking(size)
    for name, dims in [(n, d) for n, d, _ in drones] + list(packages.items()):
        if door is not None and not passes_door(dims, door):
            raise InputDataError(f"{name} box {tuple(dims)} does not pass the door {tuple(door)}")
    free: list[Cuboid] = [(0, 0, 0, *size)]

    # Drone boxes: largest first, as compact blocks, nearest the front wall (x = 0).
    order = sorted(drones, key=lambda d: -math.prod(d[1]))
    for name, dims, count in order:
        pending = [(count, True)]
        while pending:
            n, as_block = pending.pop()
            placed = False
            for space in sorted(free, key=lambda c: (c[0], c[2], c[1])):
                fit = _drone_block(space, dims, n) if as_block else _drone_block(space, dims, 1)
                if fit is None:
                    continue
                _, r, (nx, ny, nz) = fit
                block = Block(name, *space[:3], *r, kind="drone", nx=nx, ny=ny, nz=nz)
                result.blocks.append(block)
                free.remove(space)
                free.extend(_split(space, block.size))
                placed = True
                break
            if not placed and as_block and n > 1:
                pending.extend([(1, False)] * n)  # fall back to one box at a time
            elif not placed:
                result.unplaced.append(name)

    # Packages: fill the free cuboids, largest first, slab by slab.
    wanted = {n: float(d) for n, d in demand.items() if d > 0}
    if not wanted:
        return result
    stock = dict.fromkeys(wanted, 0)
    tie = itertools.count()
    queue = [(-math.prod(c[3:]), next(tie), c) for c in free]
    heapq.heapify(queue)
    while queue:
        _, _, space = heapq.heappop(queue)
        axis = int(np.argmax(space[3:]))
        options = {}
        for name in wanted:
            best = _best_orientation(space, packages[name], axis)
            if best is not None:
                options[name] = best
        if not options:
            continue
        layers = dict.fromkeys(options, 0)
        used = 0
        length = space[3 + axis]
        while True:
            fits = [n for n in options if options[n][1][axis] <= length - used]
            if not fits:
                break
            behind = min(
                fits,
                key=lambda n: (
                    (stock[n] + layers[n] * options[n][2] * options[n][3]) / wanted[n],
                    n,
                ),
            )
            layers[behind] += 1
            used += options[behind][1][axis]
        offset = 0
        for name, n_layers in layers.items():
            if n_layers == 0:
                continue
            _, r, nb, nc = options[name]
            counts = [0, 0, 0]
            others = [a for a in range(3) if a != axis]
            counts[axis], counts[others[0]], counts[others[1]] = n_layers, nb, nc
            origin = list(space[:3])
            origin[axis] += offset
            block = Block(name, *origin, *r, "package", *counts)
            result.blocks.append(block)
            stock[name] += block.count
            slab = list(space)
            slab[axis] += offset
            slab[3 + axis] = r[axis] * n_layers
            for c in _split(tuple(slab), block.size):
                heapq.heappush(queue, (-math.prod(c[3:]), next(tie), c))
            offset += r[axis] * n_layers
        rest = list(space)
        rest[axis] += offset
        rest[3 + axis] -= offset
        if rest[3 + axis] > 0:
            heapq.heappush(queue, (-math.prod(rest[3:]), next(tie), tuple(rest)))
    _fill_gaps(result, packages, wanted, stock)
    return result


def supporting_days(counts: Mapping[str, int], demand: Mapping[str, float]) -> float:
    """Days of demand the stock covers: min over types with demand of count / daily demand."""
    days = [counts.get(n, 0) / d for n, d in demand.items() if d > 0]
    return math.floor(min(days)) if days else math.inf


def days_volume_bound(
    container: Sequence[int],
    drone_volume: float,
    packages: Mapping[str, Sequence[int]],
    demand: Mapping[str, float],
) -> float:
    """Upper bound on supporting days by volume: free volume / volume of one day's packages."""
    day = sum(d * math.prod(packages[n]) for n, d in demand.items() if d > 0)
    if day == 0:
        return math.inf
    return math.floor((math.prod(container) - drone_volume) / day)


def rotation_label(nominal: Sequence[int], placed: Sequence[int]) -> str:
    """Which nominal edge (L, W, H) of a box lies along x, y, z, e.g. ``"WLH"``."""
    labels = list("LWH")
    left = list(zip(labels, (int(v) for v in nominal), strict=True))
    out = []
    for edge in placed:
        i = next(i for i, (_, v) in enumerate(left) if v == int(edge))
        out.append(left.pop(i)[0])
    return "".join(out)


def pack_base_containers(
    fleet_table: pd.DataFrame,
    assignment: pd.DataFrame,
    destinations: pd.DataFrame,
    fleet,
) -> tuple[pd.DataFrame, pd.DataFrame, dict[int, ContainerPacking]]:
    """Pack one container per base: its drones, then packages in its destinations' demand.

    Returns the summary (one row per base: counts per package and drone, fill ratio,
    supporting days and its volume bound), the item table (base, name, kind, corner,
    edges, rotation) and the packings.
    """
    from dronego.fleet.tables import SIZE

    box = fleet.container
    size = tuple(int(box[c]) for c in SIZE)
    door = (int(box["door_width_in"]), int(box["door_height_in"]))
    packages = {
        n: tuple(int(v) for v in fleet.packages.loc[n, list(SIZE)]) for n in fleet.packages.index
    }
    demand_table = destinations.set_index("id")[list(fleet.packages.index)]
    nominal = {
        **packages,
        **{d: tuple(int(v) for v in fleet.drones.loc[d, list(SIZE)]) for d in fleet.drones.index},
    }
    summary, items, packings = [], [], {}
    for base in sorted(fleet_table["base"].unique()):
        mine = fleet_table[fleet_table["base"] == base]
        drones = [(r["drone"], nominal[r["drone"]], int(r["count"])) for _, r in mine.iterrows()]
        dests = assignment.loc[assignment["base"] == base, "destination"]
        demand = demand_table.loc[list(dests)].sum().to_dict()
        packing = pack_container(size, drones, packages, demand, door=door)
        packings[int(base)] = packing
        table = packing.items()
        table.insert(0, "base", int(base))
        table["rotation"] = [
            rotation_label(nominal[n], (a, b, c))
            for n, a, b, c in zip(table["name"], table["dx"], table["dy"], table["dz"], strict=True)
        ]
        items.append(table)
        counts = packing.counts("package")
        drone_volume = sum(math.prod(d) * n for _, d, n in drones)
        row = {"base": int(base), "destinations": ";".join(dests)}
        row.update({f"{n}_per_day": float(demand[n]) for n in packages})
        row.update({n: counts.get(n, 0) for n in packages})
        row.update({f"drone_{n}": c for n, c in packing.counts("drone").items()})
        row.update(
            {
                "unplaced_drones": ";".join(packing.unplaced),
                "packed_volume_in3": packing.packed_volume(),
                "container_volume_in3": math.prod(size),
                "fill_ratio": round(packing.fill_ratio(), 4),
                "supporting_days": supporting_days(counts, demand),
                "supporting_days_volume_bound": days_volume_bound(
                    size, drone_volume, packages, demand
                ),
            }
        )
        summary.append(row)
    table = pd.DataFrame(summary)
    drone_columns = sorted(c for c in table.columns if c.startswith("drone_"))
    table[drone_columns] = table[drone_columns].fillna(0).astype(int)
    first = ["base", "destinations", *[f"{n}_per_day" for n in packages], *packages, *drone_columns]
    table = table[first + [c for c in table.columns if c not in first]]
    return table, pd.concat(items, ignore_index=True), packings
