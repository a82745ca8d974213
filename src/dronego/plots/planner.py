"""Figures of the planner (docs/model.md section 9): each base's planned routes beside the walk's
on a map zoomed to that base's routes, and the set coverage of a solve against solver time."""

from __future__ import annotations

import math
import os
import textwrap

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import LightSource, to_rgb
from matplotlib.transforms import ScaledTranslation

from dronego.data.field import Field
from dronego.plots.common import ROAD_CMAP, SEA_COLOUR, draw_base, draw_no_fly, save_figure
from dronego.plots.routes import zoom_box

#: Colours of the planner's routes (vehicle 1, 2, ...): blues, greens and violets, apart from
#: the yellow-to-dark-red of the roads.
PLANNER_COLOURS = ("#1d4ed8", "#059669", "#7c3aed", "#0891b2", "#db2777", "#4d7c0f")
#: Colours of the walk's routes (drawn dashed): the best single route, then the greedy set.
WALK_COLOURS = ("#111111", "#6b7280", "#92400e", "#374151", "#9ca3af", "#78350f")
#: The planner's problems, in the order of the figures' rows: (problem, row label).
PROBLEMS = (("single", "single-route problem"), ("fleet", "fleet problem"))
#: Colour of land cells in the zoomed maps (hillshaded), light so that the routes stand out.
LAND_COLOUR = "#f3eee2"
#: What the background of the zoomed maps is, said under the figure.
FIELD_NOTE = (
    "Background: the field, land in light beige (hillshaded), sea in light blue, roads coloured "
    "by importance "
    "(yellow 1 = secondary to dark red 2 = motorway), no-fly zones hatched in red. Coverage: "
    "road importance of a route's distinct cells; set coverage counts a cell shared by routes "
    "once."
)


def light_relief(field: Field) -> np.ndarray:
    """RGB image (rows, columns, 3; floats in [0, 1]) of the field: land in
    :data:`LAND_COLOUR` darkened by its hillshade (by at most a quarter), sea in
    :data:`SEA_COLOUR` (the ground of no-fly zones is drawn as land)."""
    shade = LightSource(azdeg=315, altdeg=45).hillshade(
        field.elevation.astype(float),
        vert_exag=3,
        dx=field.grid.cell_size,
        dy=field.grid.cell_size,
    )
    image = np.asarray(to_rgb(LAND_COLOUR)) * (0.75 + 0.25 * shade)[..., None]
    image[~field.ground()] = to_rgb(SEA_COLOUR)
    return image


def window(field: Field, box: tuple[float, float, float, float]) -> tuple[slice, slice, tuple]:
    """The (rows, cols) slices of the field's cells that cover ``box`` (xmin, ymin, xmax, ymax
    in m of the grid CRS), clipped to the grid, and their extent in km for ``imshow``."""
    t = field.grid.transform
    xmin, ymin, xmax, ymax = box
    c0 = max(0, math.floor((xmin - t.c) / t.a))
    c1 = min(field.grid.width, math.ceil((xmax - t.c) / t.a))
    r0 = max(0, math.floor((ymax - t.f) / t.e))
    r1 = min(field.grid.height, math.ceil((ymin - t.f) / t.e))
    extent = (
        (t.c + c0 * t.a) / 1000,
        (t.c + c1 * t.a) / 1000,
        (t.f + r1 * t.e) / 1000,
        (t.f + r0 * t.e) / 1000,
    )
    return slice(r0, r1), slice(c0, c1), extent


def _draw_window(ax, field: Field, relief: np.ndarray, box) -> None:
    """The field inside ``box`` (hillshade, sea, roads by importance, no-fly zones) on ``ax``,
    in km."""
    rows, cols, extent = window(field, box)
    ax.set_facecolor(SEA_COLOUR)
    ax.imshow(relief[rows, cols], extent=extent, interpolation="nearest")
    importance = field.importance[rows, cols]
    roads = np.ma.masked_where(importance <= 0, importance)
    ax.imshow(
        roads, extent=extent, cmap=ROAD_CMAP, vmin=0.9, vmax=2.1, interpolation="nearest", alpha=0.7
    )
    draw_no_fly(ax, field)
    ax.set_xlim(box[0] / 1000, box[2] / 1000)
    ax.set_ylim(box[1] / 1000, box[3] / 1000)
    ax.set_aspect("equal")
    ax.set_xlabel("x (km, grid CRS)")
    ax.set_ylabel("y (km, grid CRS)")


def _line(ax, geometry, colour, label, dashed=False) -> None:
    xy = np.asarray(geometry.coords)[:, :2] / 1000
    ax.plot(
        xy[:, 0],
        xy[:, 1],
        color=colour,
        lw=1.5 if dashed else 2.2,
        ls=(0, (4, 2)) if dashed else "-",
        alpha=0.95,
        label=label,
        zorder=4 if dashed else 5,
    )


def _summary_line(summary: pd.DataFrame | None, base: int, problem: str) -> str:
    """'planner <coverage> vs walk <coverage> (ratio r)' of summary.csv's row, or ''."""
    if summary is None:
        return ""
    row = summary[(summary["base"] == base) & (summary["problem"] == problem)]
    if row.empty:
        return ""
    r = row.iloc[0]
    walk = "walk's best feasible route" if problem == "single" else "walk's greedy set"
    return (
        f"set coverage: planner {r['coverage']:.1f} vs {walk} {r['walk_coverage']:.1f} "
        f"(ratio {r['ratio']:.2f})"
    )


def plot_planner_routes(
    field: Field,
    planned,
    walk_best,
    walk_fleet,
    bases: pd.DataFrame,
    path: str | os.PathLike[str],
    summary: pd.DataFrame | None = None,
    experiment: str = "modified",
    drone: str = "",
    title: str = "Planned routes vs walk routes",
    dpi: int = 130,
) -> list[tuple[float, float, float, float]]:
    """One column per base, one row per problem (single route; the fleet's routes), each panel
    zoomed to that base's routes (:func:`~dronego.plots.routes.zoom_box` of all the routes
    drawn for the base, the same box in both rows) over the field.

    ``planned``: the planner's routes as :func:`dronego.walk.batch.best_routes` exports them
    (base, problem, vehicle, walker, coverage, distance_m; LineStrings, any CRS); ``walk_best``:
    the walk's best feasible single route of each base (base, walker, coverage, distance_m);
    ``walk_fleet``: the walk's greedy fleet set (base, order, walker, coverage, distance_m);
    ``bases``: base, x, y (m); ``summary``: results/plans/summary.csv for each panel's set
    coverage against the walk's. The planner's routes are solid, the walk's (experiment
    ``experiment``) dashed; each legend entry gives the route's coverage and length. Returns
    the zoom box of each base (grid CRS, m), in base order."""
    crs = field.grid.crs
    planned = planned.to_crs(crs)
    walk_best = walk_best.to_crs(crs)
    walk_fleet = walk_fleet.to_crs(crs)
    numbers = sorted(int(b) for b in planned["base"].unique())
    relief = light_relief(field)
    fig, axes = plt.subplots(
        len(PROBLEMS), len(numbers), figsize=(6.2 * len(numbers), 12.8), dpi=dpi, squeeze=False
    )
    boxes = []
    for j, base in enumerate(numbers):
        mine = planned[planned["base"] == base]
        best = walk_best[walk_best["base"] == base]
        fleet = walk_fleet[walk_fleet["base"] == base].sort_values("order")
        box = zoom_box(pd.concat([mine.geometry, best.geometry, fleet.geometry]), crs)
        boxes.append(box)
        for i, (problem, label) in enumerate(PROBLEMS):
            ax = axes[i, j]
            _draw_window(ax, field, relief, box)
            if problem == "single":
                walk_routes = [
                    (r, f"walk's best feasible route (walker {int(r.walker)})")
                    for r in best.itertuples()
                ]
            else:
                walk_routes = [
                    (r, f"walk's greedy route {int(r.order)} (walker {int(r.walker)})")
                    for r in fleet.itertuples()
                ]
            for k, (r, name) in enumerate(walk_routes):
                text = f"{name}: coverage {r.coverage:.1f}, {r.distance_m / 1000:.1f} km"
                _line(ax, r.geometry, WALK_COLOURS[k % len(WALK_COLOURS)], text, dashed=True)
            routes = mine[mine["problem"] == problem].sort_values("vehicle")
            for r in routes.itertuples():
                colour = PLANNER_COLOURS[(int(r.vehicle) - 1) % len(PLANNER_COLOURS)]
                text = (
                    f"planner route {int(r.vehicle)}: coverage {r.coverage:.1f}, "
                    f"{r.distance_m / 1000:.1f} km"
                )
                _line(ax, r.geometry, colour, text)
            for _, b in bases[bases["base"] == base].iterrows():
                draw_base(ax, b, "white", size=70, zorder=7)
            n = len(routes)
            heading = f"base {base}, {label}" + (f" ({n} routes)" if problem == "fleet" else "")
            line = _summary_line(summary, base, problem)
            ax.set_title(heading + (f"\n{line}" if line else ""), fontsize=10)
            # below the map and its axis label, so that no route is hidden behind it
            below = ax.transAxes + ScaledTranslation(0, -34 / 72, fig.dpi_scale_trans)
            ax.legend(
                loc="upper center",
                bbox_to_anchor=(0.5, 0),
                bbox_transform=below,
                fontsize=8,
                frameon=False,
            )
    who = f", reconnaissance drone {drone}" if drone else ""
    heading = (
        f"{title}: the planner's routes (solid) and walk experiment {experiment}'s (dashed){who};"
        " each panel zoomed to its base's routes"
    )
    chars = int(11 * fig.get_figwidth())  # about what one line of 11 pt text holds
    fig.suptitle("\n".join(textwrap.fill(t, chars) for t in (heading, FIELD_NOTE)), fontsize=11)
    save_figure(fig, path)
    return boxes


def plot_plan_progress(
    progress: pd.DataFrame,
    path: str | os.PathLike[str],
    summary: pd.DataFrame | None = None,
    title: str = "Planner: set coverage against solver time",
    dpi: int = 130,
) -> None:
    """Set coverage against solver time (s) of each base's solve, one panel per problem and one
    line per base, a point at every checkpoint of results/plans/{base}_progress.csv (base,
    problem, routes, time_s, set_coverage). Every line is one solve observed at its
    checkpoints (0 s: its start); the search does not depend on when it stops, so each point
    is also what a run with that time limit returns. With ``summary``
    (results/plans/summary.csv), the walk's figure of each base is a dotted line in the base's
    colour."""
    problems = [(p, label) for p, label in PROBLEMS if (progress["problem"] == p).any()]
    fig, axes = plt.subplots(
        1, len(problems), figsize=(6.4 * len(problems), 4.6), dpi=dpi, squeeze=False
    )
    palette = plt.get_cmap("tab10")
    for ax, (problem, label) in zip(axes[0], problems, strict=True):
        rows = progress[progress["problem"] == problem]
        for base, curve in rows.groupby("base"):
            curve = curve.sort_values("time_s")
            colour = palette((int(base) - 1) % 10)
            n = int(curve["routes"].iloc[0])
            ax.plot(
                curve["time_s"],
                curve["set_coverage"],
                marker="o",
                color=colour,
                label=f"base {base} ({n} route{'s' if n > 1 else ''})",
            )
            if summary is not None:
                walk = summary[(summary["base"] == base) & (summary["problem"] == problem)]
                if len(walk):
                    ax.axhline(
                        walk["walk_coverage"].iloc[0],
                        color=colour,
                        ls=":",
                        lw=1.2,
                        label=f"base {base}: walk ({walk['walk_experiment'].iloc[0]})",
                    )
        # One tick per checkpoint; the solves' end times (a few ms past their limit) share one.
        times = sorted({round(float(t)) for t in rows["time_s"]})
        ax.set_xticks(times)
        ax.set_xticklabels([f"{t:g}" for t in times], fontsize=8)
        ax.set_xlabel("solver time (s): checkpoints of the same solve")
        ax.set_ylabel("set coverage (road importance)")
        ax.set_title(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{title} (each line is one solve, observed at its checkpoints)", fontsize=11)
    save_figure(fig, path)
