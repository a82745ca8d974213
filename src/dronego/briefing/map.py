"""Page 1 of a base's briefing: a map zoomed to the base's reach, readable in black and white:
the roads in grey by importance, the first day's sorties each in its own colour, line style and
marker with its take-off order as a number, the no-fly zones hatched, the base and its
destinations, km axes and a scale bar."""

from __future__ import annotations

from collections.abc import Sequence

import geopandas as gpd
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.colors import ListedColormap
from shapely.geometry import MultiPoint

from dronego.data.field import Field
from dronego.plots.common import SEA_COLOUR, draw_base, draw_destinations, draw_no_fly
from dronego.plots.planner import light_relief, window
from dronego.plots.routes import zoom_box

#: Colours of the sorties by take-off order (dark, apart from the grey roads).
SORTIE_COLOURS = ("#1d4ed8", "#b91c1c", "#047857", "#7c3aed", "#c2410c", "#0e7490", "#be185d")
#: Line styles of the sorties by take-off order: with the colours and markers, no two of the
#: first 28 sorties look alike in black and white.
SORTIE_STYLES = ("-", (0, (6, 2)), (0, (1, 1.5)), (0, (6, 2, 1, 2)))
#: Markers along each sortie, by take-off order.
SORTIE_MARKERS = ("o", "s", "^", "D", "v", "P", "X")
#: Road importance in grey: light for the lowest weight, black for motorways (0.9 to 2.1).
ROAD_GREYS = ListedColormap(["#b0b0b0", "#808080", "#4a4a4a", "#111111"])


def route_xy(field: Field, route: np.ndarray) -> np.ndarray:
    """(n, 2) x, y (km, grid CRS) of the centres of a route's cells (flat indices)."""
    cells = np.asarray(route, dtype=np.int64)
    rows, cols = np.divmod(cells, field.grid.width)
    t = field.grid.transform
    x = t.c + (cols + 0.5) * t.a
    y = t.f + (rows + 0.5) * t.e
    return np.column_stack([x, y]) / 1000.0


def reach_box(
    field: Field, routes: Sequence[np.ndarray], points_m: np.ndarray
) -> tuple[float, float, float, float]:
    """(xmin, ymin, xmax, ymax) in m of the grid CRS of a map of a base's reach: the cells of
    ``routes`` (flat indices: the road cells within reach of the base,
    :func:`dronego.routes.reach.reach_cells`, and its sorties) and ``points_m`` ((n, 2) x, y
    in m: the base and its destinations), widened as :func:`~dronego.plots.routes.zoom_box`
    does."""
    xy = [1000.0 * route_xy(field, r) for r in routes if len(r)]
    every = np.vstack([*xy, np.asarray(points_m, float).reshape(-1, 2)])
    shape = gpd.GeoSeries([MultiPoint(every)], crs=field.grid.crs)
    return zoom_box(shape, field.grid.crs)


def sortie_style(order: int) -> dict:
    """Colour, line style and marker of the sortie flown ``order``-th (1, 2, ...)."""
    i = order - 1
    return {
        "color": SORTIE_COLOURS[i % len(SORTIE_COLOURS)],
        "ls": SORTIE_STYLES[(i // len(SORTIE_COLOURS)) % len(SORTIE_STYLES)],
        "marker": SORTIE_MARKERS[i % len(SORTIE_MARKERS)],
    }


def nice_length_km(span_km: float) -> float:
    """A round scale bar length (1, 2, 5 x 10^k km) of about a fifth of ``span_km``."""
    target = max(span_km / 5.0, 1e-3)
    power = 10.0 ** np.floor(np.log10(target))
    return float(max(m * power for m in (1, 2, 5) if m * power <= target))


def draw_scale_bar(ax, box: tuple[float, float, float, float]) -> None:
    """A black and white scale bar in the lower left of a map in km."""
    xmin, ymin, xmax, ymax = (v / 1000 for v in box)
    length = nice_length_km(xmax - xmin)
    x0, y0 = xmin + 0.04 * (xmax - xmin), ymin + 0.05 * (ymax - ymin)
    ax.plot([x0, x0 + length], [y0, y0], color="k", lw=4, solid_capstyle="butt", zorder=8)
    ax.plot([x0, x0 + length / 2], [y0, y0], color="white", lw=2, solid_capstyle="butt", zorder=9)
    ax.text(
        x0 + length / 2,
        y0 + 0.015 * (ymax - ymin),
        f"{length:g} km",
        ha="center",
        va="bottom",
        fontsize=9,
        zorder=9,
        bbox={"facecolor": "white", "edgecolor": "none", "alpha": 0.8, "pad": 1},
    )


def draw_reach_map(
    ax,
    field: Field,
    box: tuple[float, float, float, float],
    base: pd.Series,
    destinations: pd.DataFrame,
    sorties: pd.DataFrame,
    routes: Sequence[np.ndarray],
) -> None:
    """The map of page 1 on ``ax`` (axes in km of the grid CRS), inside ``box`` (m):
    hillshaded land, sea, the roads in grey by importance, the no-fly zones, the first day's
    ``sorties`` (their table rows in take-off order, with ``routes``: flat cells) styled by
    :func:`sortie_style`, each labelled with its order at its farthest cell from the base;
    ``base`` (base, x, y in m) and ``destinations`` (id, x, y in m)."""
    rows, cols, extent = window(field, box)
    ax.set_facecolor(SEA_COLOUR)
    ax.imshow(light_relief(field)[rows, cols], extent=extent, interpolation="nearest")
    importance = field.importance[rows, cols]
    roads = np.ma.masked_where(importance <= 0, importance)
    ax.imshow(roads, extent=extent, cmap=ROAD_GREYS, vmin=0.9, vmax=2.1, interpolation="nearest")
    draw_no_fly(ax, field)
    origin = np.array([base["x"], base["y"]]) / 1000
    for order, (row, route) in enumerate(zip(sorties.itertuples(), routes, strict=True), 1):
        xy = route_xy(field, route)
        style = sortie_style(order)
        every = max(1, len(xy) // 6)
        ax.plot(
            xy[:, 0],
            xy[:, 1],
            color=style["color"],
            ls=style["ls"],
            lw=1.8,
            marker=style["marker"],
            markevery=every,
            markersize=5,
            markerfacecolor="white",
            zorder=5,
            label=f"{order}: drone {int(row.drone)} sortie {int(row.sortie)}, "
            f"{row.length_km:.1f} km",
        )
        far = xy[np.argmax(np.hypot(*(xy - origin).T))]
        ax.annotate(
            str(order),
            far,
            ha="center",
            va="center",
            fontsize=8,
            weight="bold",
            color=style["color"],
            zorder=9,
            bbox={"boxstyle": "circle,pad=0.2", "facecolor": "white", "edgecolor": style["color"]},
        )
    draw_base(ax, base, "white", size=90, zorder=7)
    if len(destinations):
        draw_destinations(ax, destinations, zorder=6)
    draw_scale_bar(ax, box)
    ax.set_xlim(box[0] / 1000, box[2] / 1000)
    ax.set_ylim(box[1] / 1000, box[3] / 1000)
    ax.set_aspect("equal")
    ax.set_xlabel("x (km, grid CRS)")
    ax.set_ylabel("y (km, grid CRS)")


def map_page(
    field: Field,
    box: tuple[float, float, float, float],
    base: pd.Series,
    destinations: pd.DataFrame,
    sorties: pd.DataFrame,
    routes: Sequence[np.ndarray],
    title: str,
    subtitle: str,
    page_in: tuple[float, float],
):
    """Page 1 as a figure of ``page_in`` inches: ``title`` and ``subtitle`` over the map of
    :func:`draw_reach_map`, its legend (sorties, no-fly zones, destinations) on the right."""
    fig = plt.figure(figsize=page_in)
    ax = fig.add_axes((0.06, 0.07, 0.6, 0.78))
    draw_reach_map(ax, field, box, base, destinations, sorties, routes)
    fig.text(0.04, 0.95, title, fontsize=16, weight="bold", va="top")
    fig.text(0.04, 0.91, subtitle, fontsize=10, va="top")
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(
            handles,
            labels,
            loc="upper left",
            bbox_to_anchor=(0.69, 0.88),
            fontsize=8,
            frameon=False,
            ncol=1 if len(handles) <= 30 else 2,
        )
    fig.text(
        0.69,
        0.06,
        "Roads in grey, darker = more important; sorties numbered in "
        "take-off order (table on page 2); base: white square; destinations: stars; "
        "no-fly zones hatched.",
        fontsize=8,
        va="bottom",
        wrap=True,
    )
    return fig
