"""Figures of the fleet stages: 3-D packings (cargo bays, containers) and the bases map."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Circle
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from dronego.data.field import Field
from dronego.files import atomic_path
from dronego.plots.common import draw_base, draw_destinations

COLOURS = {
    "MED1": "#e4572e",
    "MED2": "#29335c",
    "MED3": "#f3a712",
    "A": "#669bbc",
    "B": "#4c956c",
    "C": "#8e7dbe",
    "D": "#a8c686",
    "E": "#bc6c25",
    "F": "#2a9d8f",
    "G": "#9d4edd",
    "H": "#6c757d",
}


def _faces(x, y, z, dx, dy, dz):
    corners = np.array(
        [
            [x, y, z],
            [x + dx, y, z],
            [x + dx, y + dy, z],
            [x, y + dy, z],
            [x, y, z + dz],
            [x + dx, y, z + dz],
            [x + dx, y + dy, z + dz],
            [x, y + dy, z + dz],
        ]
    )
    index = [[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [1, 2, 6, 5], [0, 3, 7, 4]]
    return [corners[i] for i in index]


def draw_boxes(ax, bin_size: Sequence[float], boxes: Sequence[Mapping[str, Any]], alpha=0.85):
    """Draw cuboids (dicts with name, x, y, z, dx, dy, dz and optionally alpha) inside a
    wire-frame bin."""
    for b in boxes:
        colour = COLOURS.get(str(b["name"]), "#999999")
        ax.add_collection3d(
            Poly3DCollection(
                _faces(b["x"], b["y"], b["z"], b["dx"], b["dy"], b["dz"]),
                facecolors=colour,
                edgecolors="k",
                linewidths=0.3,
                alpha=b.get("alpha", alpha),
            )
        )
    ax.add_collection3d(
        Poly3DCollection(
            _faces(0, 0, 0, *bin_size),
            facecolors=(0, 0, 0, 0),
            edgecolors="#333333",
            linewidths=0.8,
        )
    )
    ax.set_xlim(0, bin_size[0])
    ax.set_ylim(0, bin_size[1])
    ax.set_zlim(0, bin_size[2])
    ax.set_box_aspect(tuple(float(v) for v in bin_size))
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    ax.set_zlabel("z (in)")


def _save(fig, path):
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)


def plot_bay_packings(
    chosen: Sequence[tuple[str, str, Mapping[str, Any]]], path: str | os.PathLike[str], dpi=110
) -> None:
    """One 3-D panel per (destination, drone, placement) with its bay and boxes."""
    n = max(1, len(chosen))
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig = plt.figure(figsize=(4 * cols, 4 * rows), dpi=dpi)
    for i, (dest, drone, placement) in enumerate(chosen, start=1):
        ax = fig.add_subplot(rows, cols, i, projection="3d")
        draw_boxes(ax, placement["bay_in"], placement["boxes"])
        names = ", ".join(sorted({b["name"] for b in placement["boxes"]}))
        ax.set_title(f"{dest}: drone {drone}, bay {placement['bay']}\n{names}", fontsize=9)
    _save(fig, path)


def plot_containers(
    packings: Sequence[tuple[str, Sequence[int], Sequence[Mapping[str, Any]]]],
    path: str | os.PathLike[str],
    dpi=110,
) -> None:
    """One 3-D panel per container: (title, container size, blocks as box dicts)."""
    n = max(1, len(packings))
    fig = plt.figure(figsize=(10, 3.8 * n + 0.6), dpi=dpi)
    for i, (title, size, blocks) in enumerate(packings, start=1):
        ax = fig.add_subplot(n, 1, i, projection="3d")
        draw_boxes(ax, size, blocks, alpha=0.9)
        ax.view_init(elev=24, azim=-62)
        ax.set_yticks([0, size[1]])
        ax.set_zticks([0, size[2]])
        ax.set_title(title, fontsize=9)
    shown = sorted({str(b["name"]) for _, _, blocks in packings for b in blocks})
    handles = [plt.Rectangle((0, 0), 1, 1, color=COLOURS.get(n, "#999999")) for n in shown]
    fig.legend(handles, shown, loc="lower center", ncol=len(shown), fontsize=8)
    _save(fig, path)


def reach_label(row: Mapping[str, Any], range_model: str) -> tuple[str, str] | None:
    """(kind, label) of a destination row of base_destinations.csv that the map marks:
    ``("unreachable", "CMC: 4.34 km short (C)")``, ``("tight", "HPS: 0.07 km margin (F)")``,
    or None when it is reached with room to spare."""
    drone = row.get("delivery_drone")
    drone = drone if isinstance(drone, str) and drone else "none"
    if not bool(row.get(f"reachable_{range_model}", True)):
        shortfall = row.get("shortfall_km", np.nan)
        text = f"{shortfall:.2f} km short" if np.isfinite(shortfall) else "no plan"
        return "unreachable", f"{row['destination']}: {text} ({drone})"
    if bool(row.get("tight", False)):
        margin = row[f"margin_{range_model}_km"]
        return "tight", f"{row['destination']}: {margin:.2f} km margin ({drone})"
    return None


#: Marker colours of the destinations the bases map flags.
FLAG_COLOURS = {"unreachable": "#d62828", "tight": "#f77f00"}
#: tab10 colours of the bases, without its orange and red (kept for the flags).
BASE_COLOURS = [plt.get_cmap("tab10")(i) for i in (0, 2, 4, 5, 6, 7, 8, 9)]


def plot_bases(
    field: Field,
    bases: pd.DataFrame,
    destinations: pd.DataFrame,
    assignment: pd.DataFrame,
    road_points: pd.DataFrame,
    path: str | os.PathLike[str],
    title: str = "Bases",
    dpi: int = 130,
    range_model: str = "round_trip",
) -> None:
    """Map of bases, their destinations, the reach circles of each base's delivery drone
    around its destinations (round-trip solid, paper dashed) and the sampled road points;
    destinations out of reach (red cross, dashed link) and tight ones (orange ring) under
    ``range_model`` are labelled with their shortfall or margin (km). Coordinates in km of
    the grid CRS."""
    grid = field.grid
    xmin, ymin, xmax, ymax = grid.bounds
    aspect = grid.width / grid.height
    width_in = 14.0 if aspect >= 1 else 9.0
    fig, ax = plt.subplots(figsize=(width_in, width_in / aspect * 0.85 + 1.0), dpi=dpi)
    ax.imshow(
        np.where(field.land == 1, 1.0, np.nan),
        extent=(xmin / 1e3, xmax / 1e3, ymin / 1e3, ymax / 1e3),
        cmap="Greys",
        vmin=0,
        vmax=4,
        interpolation="nearest",
    )
    ax.set_facecolor("#dbe9f4")
    ax.scatter(
        road_points["x"] / 1e3,
        road_points["y"] / 1e3,
        s=1.5,
        c="#b08968",
        label="road points",
        rasterized=True,
    )
    where = destinations.set_index("id")
    flagged = []
    for i, b in bases.reset_index(drop=True).iterrows():
        colour = BASE_COLOURS[int(i) % len(BASE_COLOURS)]
        mine = assignment[assignment["base"] == b["base"]]
        for _, a in mine.iterrows():
            d = where.loc[a["destination"]]
            flag = reach_label(a, range_model)
            ax.plot(
                [b["x"] / 1e3, d["x"] / 1e3],
                [b["y"] / 1e3, d["y"] / 1e3],
                color=FLAG_COLOURS["unreachable"] if flag and flag[0] == "unreachable" else colour,
                lw=0.8,
                ls="--" if flag and flag[0] == "unreachable" else "-",
            )
            for model, style in (("round_trip", "-"), ("paper", "--")):
                radius = a["distance_km"] + a[f"margin_{model}_km"]
                if np.isfinite(radius):
                    ax.add_patch(
                        Circle(
                            (d["x"] / 1e3, d["y"] / 1e3),
                            radius,
                            fill=False,
                            ls=style,
                            lw=0.7,
                            color=colour,
                            alpha=0.7,
                        )
                    )
            if flag:
                flagged.append((d, *flag))
        draw_base(ax, b, colour, size=90)
    draw_destinations(ax, destinations, zorder=7)
    for kind in ("unreachable", "tight"):
        mine = [(d, label) for d, k, label in flagged if k == kind]
        if not mine:
            continue
        ax.scatter(
            [d["x"] / 1e3 for d, _ in mine],
            [d["y"] / 1e3 for d, _ in mine],
            s=260 if kind == "unreachable" else 420,
            marker="X" if kind == "unreachable" else "o",
            facecolors="none" if kind == "tight" else FLAG_COLOURS[kind],
            edgecolors=FLAG_COLOURS[kind],
            linewidths=2.0,
            alpha=0.6 if kind == "unreachable" else 0.9,
            zorder=8,
            label=f"{kind} ({range_model})",
        )
        for d, label in mine:
            ax.annotate(
                label,
                (d["x"] / 1e3, d["y"] / 1e3),
                xytext=(8, -16),
                textcoords="offset points",
                fontsize=8,
                color=FLAG_COLOURS[kind],
                weight="bold",
                zorder=9,
            )
    ax.set_xlim(xmin / 1e3, xmax / 1e3)
    ax.set_ylim(ymin / 1e3, ymax / 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x (km, grid CRS)")
    ax.set_ylabel("y (km, grid CRS)")
    ax.set_title(
        f"{title}: reach of each base's delivery drone around its destinations "
        f"(solid: round trip, dashed: paper model); flags under the {range_model} model",
        fontsize=10,
    )
    ax.legend(loc="lower right", fontsize=8)
    _save(fig, path)


def bay_packing_panels(
    plans: pd.DataFrame, placements: Mapping[str, Mapping[str, Any]], ranks: int = 2
) -> list[tuple[str, str, Mapping[str, Any]]]:
    """Panels of :func:`plot_bay_packings` for the paper's figure: the plans of rank at most
    ``ranks`` (longest D(l) first) of each destination, labelled with drone and rank."""
    top = plans[plans["rank"] <= ranks].sort_values(["destination", "rank"])
    return [
        (
            r["destination"],
            f"{r['drone']} (rank {r['rank']})",
            placements[r["destination"]][r["drone"]],
        )
        for _, r in top.iterrows()
    ]


def delivery_packing_panels(
    fleet: pd.DataFrame,
    assignment: pd.DataFrame,
    placements: Mapping[str, Mapping[str, Any]],
) -> list[tuple[str, str, Mapping[str, Any]]]:
    """Panels of :func:`plot_bay_packings`: the cargo-bay packing each base's delivery drone
    (``results/fleet/fleet.csv``) flies to each of its destinations (``assignment``)."""
    panels = []
    for _, row in fleet[fleet["role"].str.contains("delivery")].iterrows():
        for dest in assignment.loc[assignment["base"] == row["base"], "destination"]:
            if row["drone"] in placements.get(dest, {}):
                panels.append(
                    (f"base {row['base']}, {dest}", row["drone"], placements[dest][row["drone"]])
                )
    return panels


def container_panels(
    packings: Mapping[Any, Any],
) -> list[tuple[str, Sequence[int], list[dict[str, Any]]]]:
    """Panels of :func:`plot_containers` from ``{base: ContainerPacking}``: drone boxes
    opaque, medical packages translucent."""
    return [
        (
            f"base {b}: fill ratio {p.fill_ratio():.3f} (drones opaque, packages translucent)",
            p.container,
            [
                {
                    "name": k.name,
                    "x": k.x,
                    "y": k.y,
                    "z": k.z,
                    "dx": k.size[0],
                    "dy": k.size[1],
                    "dz": k.size[2],
                    "alpha": 0.95 if k.kind == "drone" else 0.2,
                }
                for k in p.blocks
            ],
        )
        for b, p in packings.items()
    ]
