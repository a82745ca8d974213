"""The quick-look map of the field (docs/model.md section 2)."""

from __future__ import annotations

import os

import pandas as pd

from dronego.data.field import Field

#: Colour of sea cells and of the axes behind the field.
from dronego.plots.common import (
    draw_destinations,
    draw_no_fly,
    field_axes,
    save_figure,
)


def plot_field(
    field: Field,
    destinations: pd.DataFrame,
    path: str | os.PathLike[str],
    title: str = "DroneGo field",
    dpi: int = 150,
) -> None:
    """Quick-look map: hillshaded elevation, roads coloured by importance, the no-fly zones'
    outlines (hatched), destinations.

    ``destinations`` needs columns id, x, y (metres, grid CRS).
    """
    fig, ax, image = field_axes(field, dpi)
    fig.colorbar(image, ax=ax, shrink=0.7, pad=0.01, label="road importance")
    zones = draw_no_fly(ax, field)
    if len(destinations):
        draw_destinations(ax, destinations)
    if len(destinations) or zones:
        ax.legend(loc="lower right", fontsize=8)
    ax.set_title(title)
    save_figure(fig, path)
