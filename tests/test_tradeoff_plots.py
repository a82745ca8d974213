"""The trade-offs' figures (issue 29): the points of a base's container-mix figure and the bars
of the bases-k figure, from hand-made container_mix.csv and bases_k.csv tables (the contract's
columns), checked on the figures' own artists, the PNGs read back, and the workflow script run
with the rule's input, output and param names."""

from __future__ import annotations

import math
import runpy

import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from dronego.errors import InputDataError
from dronego.plots.tradeoffs import (
    bases_k_figure,
    container_mix_figure,
    container_mix_figures,
    hours_column,
    k_bars,
    mix_points,
    plot_bases_k,
    unreachable_note,
)

from helpers import ROOT

HORIZON = 24.0
FLOOR = 30.0
TARGETS = (0.5, 0.8, 0.95)


def mix_table() -> pd.DataFrame:
    """container_mix.csv of two bases. Base 1: the paper's fill (2 B, 2806 days, 7.9 h to
    80 %), +2 B and +4 B (recommended: 3.5 h); its days span more than 20x with the floor.
    Base 2: the paper's fill (1 B, 40 days, 12 h) is recommended, +2 B and +4 B do not reach
    80 % within the horizon (NaN), +4 B is under the floor. The hours to 50 % and 95 % differ
    from those to 80 %, so a figure that read another target's column would be caught."""
    rows = []
    cases = (
        (1, (2806.0, 2000.0, 1252.0), (7.9, 5.1, 3.5), (2, 4, 6), 2),
        (2, (40.0, 31.0, 25.0), (12.0, math.nan, math.nan), (1, 3, 5), 0),
    )
    for base, days, hours, drones, best in cases:
        for mix, (d, h, n) in enumerate(zip(days, hours, drones, strict=True)):
            rows.append(
                {
                    "base": base,
                    "mix": mix,
                    "paper": mix == 0,
                    "recommended": mix == best,
                    "reconnaissance_drone": "B",
                    "extra_drones": n - drones[0],
                    "flying_reconnaissance": n,
                    "supporting_days": d,
                    "stock_floor_days": FLOOR,
                    "keeps_floor": d >= FLOOR,
                    "hours_to_50": h / 2,
                    "hours_to_80": h,
                    "hours_to_95": 2 * h if base == 1 else math.nan,
                    "share": 0.9,
                    "hours": HORIZON,
                }
            )
    return pd.DataFrame(rows)


def k_table() -> pd.DataFrame:
    """bases_k.csv of k = 1, 2, 3: k = 1 leaves CMC and HIMA out of reach and does not reach
    95 %; k = 2 is the chosen one."""
    return pd.DataFrame(
        {
            "k": [1, 2, 3],
            "chosen": [False, True, False],
            "unreachable": ["CMC;HIMA", "", np.nan],
            "shortfalls": ["CMC:33.37;HIMA:2.04", "", np.nan],
            "share": [0.97, 0.90, 0.85],
            "island_share": [0.30, 0.50, 0.60],
            "hours": HORIZON,
            "hours_to_50": [3.0, 2.0, 1.5],
            "hours_to_80": [10.0, 6.0, 4.0],
            "hours_to_95": [math.nan, 20.0, 12.0],
        }
    )


def through_csv(table: pd.DataFrame, tmp_path) -> pd.DataFrame:
    """The table written to CSV and read back, as the rule's script reads it."""
    path = tmp_path / "table.csv"
    table.to_csv(path, index=False)
    return pd.read_csv(path)


def by_gid(ax, gid: str) -> list:
    """The collections (scatter points) of ``ax`` whose gid is ``gid``."""
    return [c for c in ax.collections if c.get_gid() == gid]


def offsets(ax, gid: str) -> list[tuple[float, float]]:
    """The (x, y) of every scatter point of gid ``gid`` on ``ax``."""
    return [tuple(map(float, xy)) for c in by_gid(ax, gid) for xy in c.get_offsets()]


# --------------------------------------------------------------------------- container mixes


def test_hours_column_is_the_contracts_name():
    assert [hours_column(t) for t in TARGETS] == ["hours_to_50", "hours_to_80", "hours_to_95"]


def test_mix_points_are_the_tables_days_and_hours_at_the_target(tmp_path):
    table = through_csv(mix_table(), tmp_path)
    one = mix_points(table, 1, 0.8, HORIZON)
    own = table[table["base"] == 1]
    assert list(one["supporting_days"]) == list(own["supporting_days"])
    assert list(one["hours"]) == list(own["hours_to_80"])
    assert list(one["label"]) == ["2 B", "4 B", "6 B"]
    assert list(one["paper"]) == [True, False, False]
    assert list(one["recommended"]) == [False, False, True]
    assert one["reached"].all()
    # base 2: the mixes that do not reach 80 % are at the horizon, flagged
    two = mix_points(table, 2, 0.8, HORIZON)
    assert list(two["hours"]) == [12.0, HORIZON, HORIZON]
    assert list(two["reached"]) == [True, False, False]
    assert list(two["recommended"]) == [True, False, False]
    # flags written as text read the same
    text = table.assign(paper=table["paper"].astype(str), recommended=table["recommended"].map(int))
    assert mix_points(text, 1, 0.8, HORIZON).equals(one)


def test_container_mix_figure_draws_every_mix_and_marks_paper_recommended_and_floor():
    table = mix_table()
    fig = container_mix_figure(table, 1, 0.8, FLOOR, HORIZON)
    ax = fig.axes[0]
    expected = list(zip(table["supporting_days"][:3], table["hours_to_80"][:3], strict=True))
    assert offsets(ax, "reached") == expected
    assert offsets(ax, "not_reached") == []
    assert offsets(ax, "paper") == [expected[0]]
    assert offsets(ax, "recommended") == [expected[2]]
    [floor] = [line for line in ax.lines if line.get_gid() == "floor"]
    assert list(floor.get_xdata()) == [FLOOR, FLOOR]
    labels = [t.get_text() for t in ax.texts if t.get_gid() == "label"]
    assert labels == ["2 B", "4 B", "6 B"]
    [note] = [t.get_text() for t in ax.texts if t.get_gid() == "floor_label"]
    assert note == "stock floor 30 days"
    assert "stock floor 30 days" in [t.get_text() for t in ax.get_legend().get_texts()]
    # 2806 / 30 > 20: the days on a log axis, the floor and every point in view
    assert ax.get_xscale() == "log"
    low, high = ax.get_xlim()
    assert low < FLOOR and high > 2806
    assert ax.get_ylim()[1] > 7.9
    assert ax.get_title() == "Base 1: hours to 80 % of its reach against days of stock"
    assert "(h)" in ax.get_ylabel() and "days" in ax.get_xlabel()
    plt.close(fig)


def test_mixes_that_do_not_reach_the_target_are_drawn_at_the_horizon():
    fig = container_mix_figure(mix_table(), 2, 0.8, FLOOR, HORIZON)
    ax = fig.axes[0]
    assert offsets(ax, "reached") == [(40.0, 12.0)]
    assert offsets(ax, "not_reached") == [(31.0, HORIZON), (25.0, HORIZON)]
    assert offsets(ax, "paper") == offsets(ax, "recommended") == [(40.0, 12.0)]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "not within 24 h (drawn at the horizon)" in legend
    # 40 / 25 < 20: linear; the horizon in view
    assert ax.get_xscale() == "linear"
    assert ax.get_ylim()[1] > HORIZON
    assert ax.get_xlim()[0] < 25.0 and ax.get_xlim()[1] > 40.0
    plt.close(fig)


def test_container_mix_figures_writes_one_png_per_base(tmp_path):
    written = container_mix_figures(mix_table(), 0.8, FLOOR, HORIZON, tmp_path / "mixes")
    assert written == [tmp_path / "mixes" / "base_1.png", tmp_path / "mixes" / "base_2.png"]
    for path in written:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        image = mpimg.imread(path)
        assert image.shape[0] > 300 and image.shape[1] > 500
        assert image[..., :3].std() > 0.05  # not blank


def test_a_table_without_the_columns_it_needs_is_named():
    with pytest.raises(InputDataError, match="supporting_days"):
        mix_points(mix_table().drop(columns="supporting_days"), 1, 0.8, HORIZON)
    with pytest.raises(InputDataError, match="hours_to_80"):
        container_mix_figure(mix_table().drop(columns="hours_to_80"), 1, 0.8, FLOOR, HORIZON)
    with pytest.raises(InputDataError, match="no row of base 3"):
        mix_points(mix_table(), 3, 0.8, HORIZON)
    with pytest.raises(InputDataError, match="island_share"):
        bases_k_figure(k_table().drop(columns="island_share"), TARGETS)
    with pytest.raises(InputDataError, match="hours_to_95"):
        k_bars(k_table().drop(columns="hours_to_95"), TARGETS)


# --------------------------------------------------------------------------- numbers of bases


def test_k_bars_are_the_tables_hours_per_target():
    table = k_table()
    bars = k_bars(table, TARGETS)
    assert list(bars["k"]) == [1, 1, 1, 2, 2, 2, 3, 3, 3]
    for t in TARGETS:
        mine = bars[bars["target"] == t]
        np.testing.assert_array_equal(mine["hours"], table[hours_column(t)])
    assert list(bars["reached"]) == [True, True, False, *[True] * 6]


def test_unreachable_note_names_each_destination_with_its_shortfall():
    assert unreachable_note("CMC;HIMA", "CMC:33.37;HIMA:2.04") == (
        "out of reach:\nCMC 33.37 km short\nHIMA 2.04 km short"
    )
    assert unreachable_note("CMC", "") == "out of reach:\nCMC"
    assert unreachable_note("", "") == unreachable_note(math.nan, math.nan)
    assert unreachable_note(math.nan, math.nan) == "reaches every destination"


def test_bases_k_figure_draws_the_hours_shares_notes_and_chosen_k(tmp_path):
    table = through_csv(k_table(), tmp_path)
    fig = bases_k_figure(table, TARGETS)
    left, right = fig.axes
    for t in TARGETS:
        heights = [p.get_height() for p in left.patches if p.get_gid() == f"hours {t:g}"]
        assert heights == [h for h in table[hours_column(t)] if not math.isnan(h)]
    # k = 1 does not reach 95 %: one hatched bar up to the horizon, marked
    unreached = [p for p in left.patches if p.get_gid() == "not reached 0.95"]
    assert [p.get_height() for p in unreached] == [HORIZON]
    assert [t.get_text() for t in left.texts].count("not reached") == 1
    shares = [p.get_height() for p in right.patches if p.get_gid() == "share"]
    island = [p.get_height() for p in right.patches if p.get_gid() == "island_share"]
    assert shares == pytest.approx([97.0, 90.0, 85.0])
    assert island == pytest.approx([30.0, 50.0, 60.0])
    notes = {t.get_gid(): t.get_text() for t in left.texts if str(t.get_gid()).startswith("note")}
    assert notes == {
        "note 1": "out of reach:\nCMC 33.37 km short\nHIMA 2.04 km short",
        "note 2": "reaches every destination",
        "note 3": "reaches every destination",
    }
    ticks = [t.get_text() for t in left.get_xticklabels()]
    assert ticks == ["k = 1", "k = 2\n(chosen)", "k = 3"]
    plt.close(fig)


def test_plot_bases_k_writes_a_png(tmp_path):
    path = tmp_path / "bases_k.png"
    plot_bases_k(k_table(), TARGETS, path)
    image = mpimg.imread(path)
    assert image.shape[1] > 800 and image[..., :3].std() > 0.05


# --------------------------------------------------------------------------- the rule's script


def test_the_workflow_script_writes_the_rules_outputs(tmp_path):
    """workflow/scripts/plot_tradeoffs.py with the names rule plot_tradeoffs gives it."""
    from snakemake.iocontainers import Namedlist

    mix_table().to_csv(tmp_path / "container_mix.csv", index=False)
    k_table().to_csv(tmp_path / "bases_k.csv", index=False)
    snakemake = type(
        "Snakemake",
        (),
        {
            "input": Namedlist(
                fromdict={
                    "container_mix": str(tmp_path / "container_mix.csv"),
                    "bases_k": str(tmp_path / "bases_k.csv"),
                }
            ),
            "output": Namedlist(
                fromdict={
                    "mix_figures": str(tmp_path / "container_mix"),
                    "k_figure": str(tmp_path / "bases_k.png"),
                }
            ),
            "params": Namedlist(
                fromdict={
                    "target": 0.8,
                    "floor_days": 30,
                    "hours": 24,
                    "targets": list(TARGETS),
                }
            ),
            "log": Namedlist(fromdict={"log": str(tmp_path / "plot_tradeoffs.log")}),
        },
    )()
    runpy.run_path(
        str(ROOT / "workflow" / "scripts" / "plot_tradeoffs.py"),
        init_globals={"snakemake": snakemake},
    )
    assert sorted(p.name for p in (tmp_path / "container_mix").iterdir()) == [
        "base_1.png",
        "base_2.png",
    ]
    assert (tmp_path / "bases_k.png").stat().st_size > 10_000
    assert "2 container-mix figures" in (tmp_path / "plot_tradeoffs.log").read_text()
