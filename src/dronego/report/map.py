"""The offline interactive map of the report (plotly, the field as its background image)."""

from __future__ import annotations

import base64
import io
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from dronego.report.provenance import OSM_ATTRIBUTION

#: Line styles of the chosen routes' roles in the interactive map: (label, dash, width, shown).
ROUTE_ROLES = {
    "fleet": ("fleet routes", "solid", 2.5, True),
    "max_nc_pair": ("max-NC pair", "dot", 2.0, "legendonly"),
    "max_ccr_pair": ("max-CCR pair", "dash", 2.0, "legendonly"),
    "single": ("single-route plan", "dashdot", 2.0, "legendonly"),
}
#: The menu entry of the planner's routes, after the walk experiments.
PLANNER = "planner"
#: One colour per base (base 1 first), as in the matplotlib figures (tab10).
BASE_COLOURS = (
    "#1f77b4",
    "#ff7f0e",
    "#2ca02c",
    "#d62728",
    "#9467bd",
    "#8c564b",
    "#e377c2",
    "#7f7f7f",
    "#bcbd22",
    "#17becf",
)


def base_colour(base: int) -> str:
    """The colour of base ``base`` (1-based)."""
    return BASE_COLOURS[(int(base) - 1) % len(BASE_COLOURS)]


def field_background(field, max_width: int = 2000, quality: int = 85) -> tuple[bytes, tuple]:
    """The field (hillshade on land, roads coloured by importance, sea) warped to EPSG:4326,
    at most ``max_width`` pixels wide, as JPEG. Returns (jpeg bytes, (west, south, east, north)
    in degrees)."""
    from matplotlib.colors import to_rgb
    from PIL import Image
    from rasterio.crs import CRS
    from rasterio.warp import Resampling, calculate_default_transform, reproject

    from dronego.plots.common import ROAD_CMAP, SEA_COLOUR, shaded_relief

    grid = field.grid
    rgba = shaded_relief(field)
    roads = field.importance > 0
    colours = ROAD_CMAP((np.clip(field.importance, 0.9, 2.1) - 0.9) / 1.2)
    rgba[roads] = colours[roads]
    source = np.moveaxis((rgba[..., :3] * 255).round().astype(np.uint8), -1, 0)
    src_crs = CRS.from_user_input(grid.crs)
    transform, width, height = calculate_default_transform(
        src_crs, "EPSG:4326", grid.width, grid.height, *grid.bounds
    )
    if width > max_width:
        scale = width / max_width
        transform, width, height = calculate_default_transform(
            src_crs,
            "EPSG:4326",
            grid.width,
            grid.height,
            *grid.bounds,
            resolution=(transform.a * scale, -transform.e * scale),
        )
    warped = np.zeros((3, height, width), np.uint8)
    covered = np.zeros((height, width), np.uint8)
    for band in range(3):
        reproject(
            source[band],
            warped[band],
            src_transform=grid.transform,
            src_crs=src_crs,
            dst_transform=transform,
            dst_crs="EPSG:4326",
            resampling=Resampling.nearest,
        )
    reproject(
        np.ones(grid.shape, np.uint8),
        covered,
        src_transform=grid.transform,
        src_crs=src_crs,
        dst_transform=transform,
        dst_crs="EPSG:4326",
        resampling=Resampling.nearest,
    )
    sea = (np.array(to_rgb(SEA_COLOUR)) * 255).round().astype(np.uint8)
    warped[:, covered == 0] = sea[:, None]
    buffer = io.BytesIO()
    Image.fromarray(np.moveaxis(warped, 0, -1)).save(buffer, format="JPEG", quality=quality)
    west, north = transform.c, transform.f
    east, south = west + width * transform.a, north + height * transform.e
    return buffer.getvalue(), (west, south, east, north)


def planned_chosen_routes(planned):
    """The planner's routes (results/routes/planner/best_routes.geojson: base, problem, vehicle,
    walker, coverage, distance_m) in the form of a chosen_routes.geojson: role ``fleet`` (the
    fleet problem's routes, ``order`` their vehicle number) or ``single`` (the single-route
    problem's route)."""
    chosen = planned.copy()
    chosen["role"] = chosen["problem"].astype(str)
    chosen["order"] = chosen["vehicle"].astype(float)
    return chosen


def _route_traces(routes, experiment: str) -> list[dict[str, Any]]:
    """Plotly scatter traces (as dicts) of one experiment's chosen routes: one trace per route,
    grouped in the legend by (base, role). The planner's routes (``experiment`` "planner") are
    named by route id instead of walker, with their length when given."""
    traces = []
    seen: set[tuple[int, str]] = set()
    order = {role: i for i, role in enumerate(ROUTE_ROLES)}
    table_ = routes.assign(_order=routes["role"].map(order).fillna(len(order)))
    for r in table_.sort_values(["base", "_order"]).itertuples():
        label, dash, width, shown = ROUTE_ROLES.get(r.role, (str(r.role), "solid", 1.5, True))
        group = (int(r.base), str(r.role))
        coords = np.round(np.asarray(r.geometry.coords), 5)
        detail = f"route {int(r.order)} of the fleet set" if r.role == "fleet" else label
        who = "route id" if experiment == PLANNER else "walker"
        length = (
            f", {r.distance_m / 1000:.1f} km"
            if "distance_m" in table_.columns and not np.isnan(r.distance_m)
            else ""
        )
        traces.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": coords[:, 0].tolist(),
                "y": coords[:, 1].tolist(),
                "line": {"color": base_colour(r.base), "dash": dash, "width": width},
                "name": f"base {int(r.base)}: {label}",
                "legendgroup": f"{experiment}/{group[0]}/{group[1]}",
                "showlegend": group not in seen,
                "visible": shown,
                "hovertemplate": (
                    f"experiment {experiment}<br>base {int(r.base)}, {detail}<br>"
                    f"{who} {int(r.walker)}, coverage {r.coverage:.1f}{length}<extra></extra>"
                ),
            }
        )
        seen.add(group)
    return traces


#: The menu entries of the campaigns, after the planner: "campaign: <source>".
CAMPAIGN = "campaign: {source}"
#: The hours of a campaign the map shows (its first day).
CAMPAIGN_MAP_HOURS = 24.0


def _hour_colour(hours: float, span: float) -> str:
    """The colour of a take-off time on the viridis scale over [0, span] hours."""
    from matplotlib import colormaps
    from matplotlib.colors import to_hex

    return to_hex(colormaps["viridis"](min(max(hours / span, 0.0), 1.0)))


def _campaign_traces(sorties, source: str, span: float) -> list[dict[str, Any]]:
    """Plotly traces (as dicts) of one campaign's sorties that take off within ``span`` hours
    (results/campaign/{source}/sorties.geojson): one line per sortie coloured by its take-off
    time, grouped in the legend by base, and an invisible marker that carries the colour
    bar."""
    shown = sorties[sorties["takeoff_h"] < span].sort_values(["takeoff_h", "base", "drone"])
    traces, seen = [], set()
    for r in shown.itertuples():
        coords = np.round(np.asarray(r.geometry.coords)[:, :2], 5)
        traces.append(
            {
                "type": "scatter",
                "mode": "lines",
                "x": coords[:, 0].tolist(),
                "y": coords[:, 1].tolist(),
                "line": {"color": _hour_colour(r.takeoff_h, span), "width": 2.0},
                "name": f"base {int(r.base)}: {source} sorties",
                "legendgroup": f"campaign/{source}/{int(r.base)}",
                "showlegend": int(r.base) not in seen,
                "visible": True,
                "hovertemplate": (
                    f"{source} campaign<br>base {int(r.base)}, drone {int(r.drone)}, sortie "
                    f"{int(r.sortie)}<br>take-off {r.takeoff_h:.2f} h, landing "
                    f"{r.landing_h:.2f} h, {r.length_km:.1f} km<br>new coverage "
                    f"{r.new_coverage:.1f}<extra></extra>"
                ),
            }
        )
        seen.add(int(r.base))
    if len(shown):
        first = np.asarray(shown.iloc[0].geometry.coords)[0]
        traces.append(
            {
                "type": "scatter",
                "mode": "markers",
                "x": [float(first[0])],
                "y": [float(first[1])],
                "marker": {
                    "color": [0.0],
                    "cmin": 0.0,
                    "cmax": span,
                    "colorscale": "Viridis",
                    "showscale": True,
                    "opacity": 0.0,
                    "colorbar": {"title": {"text": "take-off (h)"}, "thickness": 14},
                },
                "hoverinfo": "skip",
                "showlegend": False,
                "name": f"{source} take-off times",
                "visible": True,
            }
        )
    return traces


def no_fly_trace(field) -> dict[str, Any] | None:
    """The "No-fly zones" layer (a plotly scatter trace as a dict, always visible) of the
    field's no-fly cells (its ``no_fly`` band), their outlines vectorised
    (:func:`dronego.data.no_fly.mask_polygons`) and filled, in lon/lat (EPSG:4326); None when
    the field has no zone."""
    import geopandas as gpd

    from dronego.data.no_fly import mask_polygons

    polygons = mask_polygons(field.no_fly, field.grid)
    if not polygons:
        return None
    x: list[float | None] = []
    y: list[float | None] = []
    for polygon in gpd.GeoSeries(polygons, crs=field.grid.crs).to_crs("EPSG:4326"):
        for ring in (polygon.exterior, *polygon.interiors):
            coords = np.round(np.asarray(ring.coords)[:, :2], 5)
            x += [*coords[:, 0].tolist(), None]
            y += [*coords[:, 1].tolist(), None]
    return {
        "type": "scatter",
        "mode": "lines",
        "x": x,
        "y": y,
        "fill": "toself",
        "fillcolor": "rgba(185, 28, 28, 0.25)",
        "line": {"color": "#b91c1c", "width": 1.5},
        "name": "No-fly zones",
        "visible": True,
        "hoverinfo": "name",
    }


def _point_trace(points, name: str, marker: dict, text, position: str, hovertext):
    """An always visible layer of labelled markers (the destinations, the bases) at the
    lon/lat points of ``points``, each with its ``text`` label at ``position`` and its
    hover text."""
    import plotly.graph_objects as go

    return go.Scatter(
        x=points.geometry.x,
        y=points.geometry.y,
        mode="markers+text",
        marker=marker,
        text=text,
        textposition=position,
        name=name,
        visible=True,
        hovertext=hovertext,
        hoverinfo="text",
    )


def interactive_map(
    field,
    bases,
    destinations,
    routes: Mapping[str, Any],
    title: str = "Bases, destinations and chosen routes",
    height: int | None = None,
    planned=None,
    campaigns: Mapping[str, Any] | None = None,
):
    """Plotly figure (lon/lat axes) of the bases, destinations and chosen routes over the field,
    self-contained (no map tiles): the field as a background image, each route a line with a
    hover label, a menu to pick the experiment and legend entries to toggle each base's routes;
    the field's no-fly zones, when it has any, as the "No-fly zones" layer (:func:`no_fly_trace`).

    ``bases``/``destinations``: the layers of results/bases/bases.gpkg (EPSG:4326); ``routes``:
    experiment -> results/combine/{experiment}/chosen_routes.geojson as a GeoDataFrame;
    ``height``: pixels (default: from the field's aspect, 400 to 800); ``planned``: the
    planner's routes (results/routes/planner/best_routes.geojson), when given the menu entry
    "planner" after the experiments, with each base's fleet routes shown and its single-route
    plan in the legend (:func:`planned_chosen_routes`); ``campaigns``: source ->
    results/campaign/{source}/sorties.geojson, each a menu entry "campaign: <source>" with
    the sorties of its first :data:`CAMPAIGN_MAP_HOURS` hours coloured by take-off time.
    """
    import plotly.graph_objects as go

    image, (west, south, east, north) = field_background(field)
    fig = go.Figure()
    fig.add_layout_image(
        source="data:image/jpeg;base64," + base64.b64encode(image).decode("ascii"),
        xref="x",
        yref="y",
        x=west,
        y=north,
        sizex=east - west,
        sizey=north - south,
        sizing="stretch",
        layer="below",
    )
    routes = dict(routes)
    if planned is not None:
        if PLANNER in routes:
            raise ValueError(f"an experiment is named {PLANNER!r}, the planner's menu entry")
        routes[PLANNER] = planned_chosen_routes(planned)
    per_experiment = {e: _route_traces(routes[e].to_crs("EPSG:4326"), e) for e in routes}
    for source, sorties in (campaigns or {}).items():
        entry = CAMPAIGN.format(source=source)
        if entry in per_experiment:
            raise ValueError(f"an experiment is named {entry!r}, a campaign's menu entry")
        per_experiment[entry] = _campaign_traces(
            sorties.to_crs("EPSG:4326"), source, CAMPAIGN_MAP_HOURS
        )
    experiments = list(per_experiment)
    shown = {e: [t["visible"] for t in per_experiment[e]] for e in experiments}
    for experiment in experiments:
        for trace in per_experiment[experiment]:
            if experiment != experiments[0]:
                trace["visible"] = False
            fig.add_trace(trace)
    zones = no_fly_trace(field)
    if zones is not None:
        fig.add_trace(zones)
    fig.add_trace(
        _point_trace(
            destinations,
            "destinations",
            {
                "symbol": "star",
                "size": 16,
                "color": "#1d4ed8",
                "line": {"color": "white", "width": 1},
            },
            destinations["id"],
            "top right",
            [
                f"<b>{d['id']}</b> {d['name']}<br>demand per day: MED1 {d['MED1']}, MED2 "
                f"{d['MED2']}, MED3 {d['MED3']}<br>base {d['base']}, {d['distance_km']:.1f} km"
                f"<br>{d['status']}"
                for _, d in destinations.iterrows()
            ],
        )
    )
    fig.add_trace(
        _point_trace(
            bases,
            "bases",
            {
                "symbol": "square",
                "size": 14,
                "color": [base_colour(b) for b in bases["base"]],
                "line": {"color": "black", "width": 1.5},
            },
            [f"base {b}" for b in bases["base"]],
            "bottom right",
            [
                f"<b>base {b['base']}</b> ({b['lat']:.4f}, {b['lon']:.4f})<br>destinations: "
                f"{str(b['destinations']).replace(';', ', ')}<br>reach margins (round trip): "
                f"{str(b['margins_round_trip_km']).replace(';', ', ')} km"
                for _, b in bases.iterrows()
            ],
        )
    )
    fixed = 2 + (zones is not None)  # no-fly zones, destinations and bases, always shown
    buttons = []
    for experiment in experiments:
        visible: list[Any] = []
        for other in experiments:
            visible += shown[other] if other == experiment else [False] * len(shown[other])
        buttons.append(
            {
                "label": experiment,
                "method": "update",
                "args": [{"visible": visible + [True] * fixed}],
            }
        )
    lat0 = math.radians((south + north) / 2)
    if height is None:
        aspect = (north - south) / ((east - west) * math.cos(lat0))
        height = int(min(800, max(400, 1000 * aspect + 120)))
    fig.update_layout(
        title={"text": title, "x": 0.01},
        height=height,
        margin={"l": 50, "r": 10, "t": 60, "b": 40},
        xaxis={"title": "longitude", "range": [west, east], "showgrid": False, "zeroline": False},
        yaxis={
            "title": "latitude",
            "range": [south, north],
            "scaleanchor": "x",
            "scaleratio": 1 / math.cos(lat0),
            "showgrid": False,
            "zeroline": False,
        },
        legend={"groupclick": "togglegroup", "bgcolor": "rgba(255,255,255,0.8)"},
        updatemenus=[
            {
                "buttons": buttons,
                "direction": "down",
                "x": 0.01,
                "xanchor": "left",
                "y": 1.0,
                "yanchor": "top",
                "showactive": True,
                "bgcolor": "white",
            }
        ]
        if len(buttons) > 1
        else [],
        plot_bgcolor="#cfe3f0",
        annotations=[
            {
                "text": f"Roads and coastline {OSM_ATTRIBUTION}; elevation NASA/USGS",
                "xref": "paper",
                "yref": "paper",
                "x": 1,
                "y": 0,
                "xanchor": "right",
                "yanchor": "bottom",
                "showarrow": False,
                "font": {"size": 10},
                "bgcolor": "rgba(255,255,255,0.7)",
            }
        ],
    )
    return fig


def figure_html(fig) -> str:
    """HTML of a plotly figure with plotly.js inlined (no CDN): it renders offline, in the
    notebook and in the nbconvert HTML (as a text/html output)."""
    return fig.to_html(
        include_plotlyjs=True,
        full_html=False,
        config={"displaylogo": False, "responsive": True, "scrollZoom": True},
    )
