"""Shared drawing helpers of the figures: the field background, no-fly zones, bases,
destinations and saving a figure."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import LightSource, ListedColormap
from matplotlib.patches import PathPatch
from matplotlib.path import Path

from dronego.data.field import Field
from dronego.data.no_fly import mask_polygons
from dronego.files import atomic_path

#: Colour of sea cells and of the axes behind the field.
SEA_COLOUR = "#cfe3f0"
#: Road importance colours, for weights 1 (secondary) to 2 (motorway) on the scale 0.9 to 2.1.
ROAD_CMAP = ListedColormap(["#ffd23f", "#f78c1f", "#e8341c", "#8e0c3a"])
#: Colour of the no-fly zones' outline and hatching.
NO_FLY_COLOUR = "#b91c1c"


def shaded_relief(field: Field) -> np.ndarray:
    """RGBA image (rows, columns, 4; floats in [0, 1]) of the field's hillshaded elevation
    on land, sea cells in :data:`SEA_COLOUR` (the ground of no-fly zones is shaded as land)."""
    on_land = field.ground()
    top = max(50.0, float(field.elevation[on_land].max())) if on_land.any() else 50.0
    shade = LightSource(azdeg=315, altdeg=45).shade(
        field.elevation.astype(float),
        cmap=plt.get_cmap("gist_earth"),
        blend_mode="soft",
        vert_exag=3,
        dx=field.grid.cell_size,
        dy=field.grid.cell_size,
        vmin=-0.2 * top,
        vmax=1.05 * top,
    )
    shade[~on_land] = (0.81, 0.89, 0.94, 1.0)
    return shade


def field_axes(field: Field, dpi: int, road_alpha: float = 1.0):
    """A figure with the field drawn: hillshaded elevation on land, sea in light blue, roads
    coloured by importance. Axes are in km of the grid CRS. Returns (fig, ax, road image)."""
    grid = field.grid
    xmin, ymin, xmax, ymax = grid.bounds
    extent = (xmin / 1000, xmax / 1000, ymin / 1000, ymax / 1000)
    aspect = grid.width / grid.height
    width_in = 14.0 if aspect >= 1 else 9.0
    fig, ax = plt.subplots(figsize=(width_in, width_in / aspect * 0.85 + 1.0), dpi=dpi)
    ax.set_facecolor(SEA_COLOUR)
    ax.imshow(shaded_relief(field), extent=extent, interpolation="nearest")
    roads = np.ma.masked_where(field.importance <= 0, field.importance)
    image = ax.imshow(
        roads,
        extent=extent,
        cmap=ROAD_CMAP,
        vmin=0.9,
        vmax=2.1,
        interpolation="nearest",
        alpha=road_alpha,
    )
    ax.set_xlabel("x (km, grid CRS)")
    ax.set_ylabel("y (km, grid CRS)")
    return fig, ax, image


def draw_no_fly(ax, field: Field, zorder: int = 3, label: bool = True) -> int:
    """The field's no-fly cells (its ``no_fly`` band) on ``ax`` (axes in km of the grid CRS)
    as red outlines with hatching, labelled "no-fly zone" once for the legend when
    ``label``. Returns the number of outlines drawn (0 when the field has no zone)."""
    polygons = mask_polygons(field.no_fly, field.grid)
    for i, polygon in enumerate(polygons):
        rings = [polygon.exterior, *polygon.interiors]
        path = Path.make_compound_path(
            *(Path(np.asarray(ring.coords)[:, :2] / 1000, closed=True) for ring in rings)
        )
        ax.add_patch(
            PathPatch(
                path,
                facecolor="none",
                edgecolor=NO_FLY_COLOUR,
                hatch="///",
                lw=1.2,
                zorder=zorder,
                label="no-fly zone" if label and i == 0 else None,
            )
        )
    return len(polygons)


def save_figure(fig, path: str | os.PathLike[str]) -> None:
    """Save a figure as PNG atomically and close it."""
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)


def draw_base(ax, base: pd.Series, colour, size: float = 90, zorder: int = 6) -> None:
    """A base (``base``, ``x``, ``y`` in m of the grid CRS) as a labelled square, axes in km."""
    x, y = base["x"] / 1000, base["y"] / 1000
    ax.scatter([x], [y], marker="s", s=size, color=colour, edgecolors="k", zorder=zorder)
    ax.annotate(
        f"base {base['base']}",
        (x, y),
        xytext=(6, -12),
        textcoords="offset points",
        fontsize=9,
        weight="bold",
    )


def draw_destinations(ax, destinations: pd.DataFrame, zorder: int = 5) -> None:
    """Destinations (id, x, y in metres of the grid CRS) as labelled stars, axes in km."""
    ax.scatter(
        destinations["x"] / 1000,
        destinations["y"] / 1000,
        marker="*",
        s=160,
        c="#1d4ed8",
        edgecolors="white",
        linewidths=0.8,
        zorder=zorder,
        label="destinations",
    )
    for _, d in destinations.iterrows():
        ax.annotate(
            d["id"],
            (d["x"] / 1000, d["y"] / 1000),
            xytext=(5, 5),
            textcoords="offset points",
            fontsize=8,
            color="#0b1f66",
            weight="bold",
        )
