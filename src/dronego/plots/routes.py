"""Maps of the best walk routes of each base (docs/model.md section 6), and the zoom box of a
set of routes for maps that show one base's routes readably."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from dronego.data.field import Field
from dronego.plots.common import (
    draw_base,
    draw_no_fly,
    field_axes,
    save_figure,
)


def plot_routes(
    field: Field,
    routes,
    bases: pd.DataFrame,
    path: str | os.PathLike[str],
    title: str = "Best routes",
    dpi: int = 150,
) -> None:
    """Routes (GeoDataFrame of LineStrings with base and rank) over the field, one colour per
    base, the best route of each base drawn thickest, the no-fly zones hatched; ``bases`` has
    base, x, y (m)."""
    fig, ax, _ = field_axes(field, dpi, road_alpha=0.45)
    if draw_no_fly(ax, field):
        ax.legend(loc="lower right", fontsize=8)
    palette = plt.get_cmap("tab10")
    projected = routes.to_crs(field.grid.crs) if len(routes) else routes
    for _, r in projected.sort_values("rank", ascending=False).iterrows():
        xy = np.asarray(r.geometry.coords) / 1000
        colour = palette((int(r["base"]) - 1) % 10)
        ax.plot(
            xy[:, 0],
            xy[:, 1],
            color=colour,
            lw=2.2 if r["rank"] == 1 else 0.8,
            alpha=1.0 if r["rank"] == 1 else 0.6,
        )
    for _, b in bases.iterrows():
        draw_base(ax, b, palette((int(b["base"]) - 1) % 10), size=80)
    ax.set_title(f"{title} (thick: highest coverage per base)")
    save_figure(fig, path)


def zoom_box(
    routes,
    crs,
    margin: float = 0.08,
    min_extent_m: float = 3000.0,
    min_aspect: float = 0.6,
) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) in metres of ``crs`` (the grid CRS) of a map zoomed to
    ``routes`` (GeoDataFrame or GeoSeries of lines, any CRS): their bounding box widened by
    ``margin`` of its larger side on every side, then each side to at least ``min_extent_m``
    and to at least ``min_aspect`` times the other, around the same centre."""
    if len(routes) == 0:
        raise ValueError("no routes to zoom to")
    xmin, ymin, xmax, ymax = routes.to_crs(crs).total_bounds
    pad = margin * max(xmax - xmin, ymax - ymin)
    sides = [(xmin - pad, xmax + pad), (ymin - pad, ymax + pad)]
    longest = max(max(high - low for low, high in sides), min_extent_m)
    box = []
    for low, high in sides:
        half = max(high - low, min_extent_m, min_aspect * longest) / 2
        centre = (low + high) / 2
        box.append((centre - half, centre + half))
    (xmin, xmax), (ymin, ymax) = box
    return float(xmin), float(ymin), float(xmax), float(ymax)
