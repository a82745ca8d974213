"""The per-base timeline of the drones (issue 28): lanes, bars, nights and clock labels of a
hand-made delivery schedule and campaign schedule, checked on the figure's own artists
against the hand-written spans, and the PNGs read back."""

from __future__ import annotations

from zoneinfo import ZoneInfo

import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import pandas as pd
import pytest
from matplotlib.patches import Rectangle

from dronego.campaign.daylight import Clock, parse_start
from dronego.errors import InputDataError
from dronego.plots.delivery import (
    STYLES,
    plot_timelines,
    timeline_bars,
    timeline_figure,
    timeline_title,
)

CLOCK = Clock(parse_start("2017-09-21T06:00", ZoneInfo("America/Puerto_Rico")))
#: Two flying days: 06:00 to 18:18 local (0 to 12.3 h and 24 to 36.3 h).
WINDOWS = pd.DataFrame({"start_h": [0.0, 24.0], "end_h": [12.3, 36.3]})

#: Base 1 delivers with B (shared with the reconnaissance: B #1 and B #2 do both, B #3 only
#: films); base 2 delivers with F #1 and films with B #1 (two drones, both numbered 1).
DELIVERIES = pd.DataFrame(
    {
        "base": [1, 1, 1, 2, 2],
        "drone": [1, 2, 1, 1, 1],
        "drone_type": ["B", "B", "B", "F", "F"],
        "destination": ["HPA", "CMC", "HPA", "PRCH", "PRCH"],
        "takeoff_h": [0.0, 0.0, 24.0, 0.0, 24.0],
        "arrival_h": [0.4, 0.3, 24.4, 0.3, 24.3],
        "departure_h": [0.6, 0.5, 24.6, 0.5, 24.5],
        "landing_h": [1.0, 0.8, 25.0, 0.8, 24.8],
    }
)
RECONNAISSANCE = pd.DataFrame(
    {
        "base": [1, 1, 1, 2],
        "drone": [3, 1, 2, 1],
        "drone_model": ["B", "B", "B", "B"],
        "takeoff_h": [0.0, 1.5, 1.0, 0.0],
        "landing_h": [0.7, 2.5, 2.0, 0.9],
    }
)


def test_a_shared_drone_has_one_lane_with_both_kinds_of_sortie():
    bars = timeline_bars(DELIVERIES, RECONNAISSANCE, 1)
    # the delivering drones first, then the one that only films
    assert list(dict.fromkeys(bars["lane"])) == ["B #1", "B #2", "B #3"]
    one = bars[bars["lane"] == "B #1"]
    assert list(zip(one["kind"], one["start_h"], one["end_h"], strict=True)) == [
        ("delivery", 0.0, 1.0),
        ("reconnaissance", 1.5, 2.5),
        ("delivery", 24.0, 25.0),
    ]
    assert list(one["destination"]) == ["HPA", "", "HPA"]
    assert one["unload_start_h"].iloc[0] == 0.4 and one["unload_end_h"].iloc[2] == 24.6
    assert set(bars.loc[bars["lane"] == "B #3", "kind"]) == {"reconnaissance"}
    assert "PRCH" not in set(bars["destination"])  # base 2's
    assert len(bars) == 3 + 2 + 1


def test_drones_of_two_types_get_their_own_lanes():
    bars = timeline_bars(DELIVERIES, RECONNAISSANCE, 2)
    assert list(dict.fromkeys(bars["lane"])) == ["F #1", "B #1"]
    assert set(bars.loc[bars["lane"] == "F #1", "kind"]) == {"delivery"}
    assert set(bars.loc[bars["lane"] == "B #1", "kind"]) == {"reconnaissance"}
    assert timeline_title(2, "F", bars) == "Base 2: delivery drone F, reconnaissance drone B"
    assert "B delivers and films" in timeline_title(
        1, "B", timeline_bars(DELIVERIES, RECONNAISSANCE, 1)
    )
    assert "no reconnaissance" in timeline_title(
        3, "F", timeline_bars(DELIVERIES, RECONNAISSANCE, 3)
    )


def bar_spans(ax) -> dict[str, list[tuple[str, float, float, str, str]]]:
    """(lane, start, end, hatch, colour) of every bar, per legend label, read off the axes."""
    lanes = [t.get_text() for t in ax.get_yticklabels()]
    out = {}
    for container in ax.containers:
        rows = []
        for bar in container:
            y = bar.get_y() + bar.get_height() / 2
            rows.append(
                (
                    lanes[round(y)],
                    round(bar.get_x(), 9),
                    round(bar.get_x() + bar.get_width(), 9),
                    bar.get_hatch() or "",
                    bar.get_facecolor(),
                )
            )
        out[container.get_label()] = sorted(rows)
    return out


def test_the_figure_draws_every_sortie_in_its_style_and_shades_the_nights():
    bars = timeline_bars(DELIVERIES, RECONNAISSANCE, 1)
    fig = timeline_figure(bars, WINDOWS, CLOCK, 48.0, "Base 1")
    ax = fig.axes[0]
    drawn = bar_spans(ax)
    deliveries = drawn["delivery sortie (out loaded, back empty)"]
    films = drawn["reconnaissance sortie"]
    unloading = drawn["unloading at the destination"]
    assert [r[:3] for r in deliveries] == [
        ("B #1", 0.0, 1.0),
        ("B #1", 24.0, 25.0),
        ("B #2", 0.0, 0.8),
    ]
    assert [r[:3] for r in films] == [("B #1", 1.5, 2.5), ("B #2", 1.0, 2.0), ("B #3", 0.0, 0.7)]
    assert [r[:3] for r in unloading] == [
        ("B #1", 0.4, 0.6),
        ("B #1", 24.4, 24.6),
        ("B #2", 0.3, 0.5),
    ]
    # two styles, told apart by colour and by hatch
    assert {r[3] for r in deliveries} == {"///"} and {r[3] for r in films} == {"..."}
    assert {r[4] for r in deliveries}.isdisjoint({r[4] for r in films})
    # the nights: 18:18 to 06:00, twice, up to the horizon (48 h); nothing else shaded
    in_bars = {id(b) for c in ax.containers for b in c}
    shaded = sorted(
        (round(p.get_x(), 9), round(p.get_x() + p.get_width(), 9))
        for p in ax.patches
        if isinstance(p, Rectangle) and id(p) not in in_bars
    )
    assert shaded == [(12.3, 24.0), (36.3, 48.0)]
    assert ax.get_xlim() == (0.0, 48.0)
    # local clock labels every 6 h: 06:00 at 0 h, local midnight labelled by its day
    ticks = list(ax.get_xticks())
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks == [0, 6, 12, 18, 24, 30, 36, 42, 48]
    assert labels == [
        "06:00",
        "12:00",
        "18:00",
        "22 Sep",
        "06:00",
        "12:00",
        "18:00",
        "23 Sep",
        "06:00",
    ]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == [
        "delivery sortie (out loaded, back empty)",
        "reconnaissance sortie",
        "unloading at the destination",
        "no flying window (night)",
    ]
    assert ax.get_title() == "Base 1"
    plt.close(fig)
    assert STYLES["delivery"]["hatch"] != STYLES["reconnaissance"]["hatch"]


def test_a_png_per_base_even_one_without_sorties(tmp_path):
    bases = pd.DataFrame({"base": [2, 1, 3], "delivery_drone": ["F", "B", "F"]})
    written = plot_timelines(
        DELIVERIES, RECONNAISSANCE, WINDOWS, bases, tmp_path / "timelines", CLOCK, hours=48.0
    )
    names = [p.name for p in written]
    assert names == ["base_1.png", "base_2.png", "base_3.png"]
    assert sorted(p.name for p in (tmp_path / "timelines").iterdir()) == names
    for path in written:
        image = mpimg.imread(path)
        assert image.ndim == 3 and image.shape[1] > 2 * image.shape[0]  # a wide strip


def test_a_schedule_without_a_needed_column_is_named():
    with pytest.raises(InputDataError, match=r"delivery schedule has no column.*arrival_h"):
        timeline_bars(DELIVERIES.drop(columns="arrival_h"), RECONNAISSANCE, 1)
    with pytest.raises(InputDataError, match=r"campaign schedule has no column.*drone_model"):
        timeline_bars(DELIVERIES, RECONNAISSANCE.drop(columns="drone_model"), 1)
