"""The report's trade-offs (issue 29): the Answer's recommendation sentence and the tables of
the "Trade-offs" section, from hand-made recommendation.csv, container_mix.csv and bases_k.csv
(the contract's columns), and the notebooks' trade-off cells executed on those files."""

from __future__ import annotations

import math
import os
import re
import types

import nbformat
import pandas as pd
import pytest

from dronego import report
from dronego.plots.tradeoffs import container_mix_figures, plot_bases_k
from dronego.report.tradeoffs import (
    base_recommendation,
    bases_k_table,
    container_mix_table,
    fill_sentence,
    package_columns,
    reasons_text,
    recommendation_sentence,
    target_columns,
)

from helpers import ROOT

HORIZON = 24.0
REASON_1 = (
    "films 80 % of the base's reach soonest (3.50 h) of the 3 mixes that keep 30 days of stock "
    "and reach every destination"
)
REASON_2 = "no mix keeps 30 days of stock and reaches every destination: the paper's fill"


def recommendation() -> pd.DataFrame:
    """recommendation.csv of three bases. Base 1: +4 B (6 B, 3.5 h, 1252 days) beside the
    paper's 2 B (7.9 h, 2806 days); base 2: the paper's fill, not within the horizon; base 3:
    +2 H (3 H, 20.25 h) where the paper's 1 H does not reach 80 % in the horizon."""
    return pd.DataFrame(
        {
            "base": [2, 1, 3],
            "mix": [0, 2, 1],
            "extra_drones": [0, 4, 2],
            "flying_reconnaissance": [1, 6, 3],
            "shipped_drones": ["B:4", "B:8;H:2", "H:6"],
            "supporting_days": [25.0, 1252.0, 40.0],
            "surge_multiple": [2, 3, math.nan],
            "target": 0.8,
            "hours_to_target": [math.nan, 3.5, 20.25],
            "paper_flying_reconnaissance": [1, 2, 1],
            "paper_supporting_days": [25.0, 2806.0, 95.0],
            "paper_surge_multiple": [2, 3, 1],
            "paper_hours_to_target": [math.nan, 7.9, math.nan],
            "reason": [REASON_2, REASON_1, "films 80 % of the base's reach soonest (20.25 h)"],
        }
    )


def container_mix() -> pd.DataFrame:
    """container_mix.csv (every column of the contract) of base 1 (B) and base 3 (H): base 1's
    paper's fill, +2 B, +4 B (recommended, the 95 % not within the horizon); base 3's paper's
    fill and +2 H (recommended, no surge)."""
    rows = []
    cases = (
        (1, "B", [(2, 2806.0, 7.9, 3), (4, 2000.0, 5.1, 3), (6, 1252.0, 3.5, 3)], 2),
        (3, "H", [(1, 95.0, math.nan, 1), (3, 40.0, 20.25, math.nan)], 1),
    )
    for base, drone, mixes, best in cases:
        for mix, (n, days, hours, surge) in enumerate(mixes):
            rows.append(
                {
                    "base": base,
                    "mix": mix,
                    "paper": mix == 0,
                    "recommended": mix == best,
                    "reconnaissance_drone": drone,
                    "extra_drones": n - mixes[0][0],
                    "flying_reconnaissance": n,
                    "shipped_drones": f"{drone}:{n + 2};F:2",
                    f"drone_{drone}": n + 2,
                    "drone_F": 2,
                    "MED1": 100 - 10 * n,
                    "MED2": 50 - 5 * n,
                    "fill_ratio": 0.61,
                    "supporting_days": days,
                    "stock_floor_days": 30.0,
                    "keeps_floor": True,
                    "delivery_sorties_per_day": 4,
                    "surge_multiple": surge,
                    "shortfalls": 0,
                    "reaches_all": True,
                    "sorties": 10 + n,
                    "hours_to_50": hours / 2,
                    "hours_to_80": hours,
                    "hours_to_95": math.nan if mix == best else 2 * hours,
                    "clock_to_50": "",
                    "clock_to_80": "",
                    "clock_to_95": "",
                    "share": 0.9,
                    "hours_to_50_all": hours,
                    "hours_to_80_all": hours,
                    "hours_to_95_all": math.nan,
                    "share_all": 0.5,
                    "hours": HORIZON,
                }
            )
    return pd.DataFrame(rows)


def bases_k() -> pd.DataFrame:
    """bases_k.csv (every column of the contract) of k = 1, 2: k = 1 leaves CMC and HIMA out
    of reach and does not reach 95 %; k = 2 is the chosen one."""
    return pd.DataFrame(
        {
            "k": [2, 1],
            "chosen": [True, False],
            "bases": ["(18.3572, -66.8031);(18.2000, -65.9000)", "(18.3000, -66.5000)"],
            "delivery_drones": ["1:B;2:F", "1:B"],
            "reaches_all": [True, False],
            "n_unreachable": [0, 2],
            "unreachable": [math.nan, "CMC;HIMA"],
            "shortfall_km": [0.0, 35.41],
            "shortfalls": [math.nan, "CMC:33.37;HIMA:2.04"],
            "delivery_shortfalls": [0, 2],
            "sorties": [40, 25],
            "hours_to_50": [2.0, 3.0],
            "hours_to_80": [6.0, 10.0],
            "hours_to_95": [20.0, math.nan],
            "clock_to_50": ["", ""],
            "clock_to_80": ["", ""],
            "clock_to_95": ["", ""],
            "share": [0.97, 0.9],
            "reach_importance": [5000.0, 3000.0],
            "island_share": [0.5, 0.3],
            "hours": HORIZON,
            "pools": ["campaign", "planned"],
        }
    )


def through_csv(table: pd.DataFrame, path) -> pd.DataFrame:
    """The table written to CSV and read back, as the notebooks read it."""
    table.to_csv(path, index=False)
    return pd.read_csv(path)


# --------------------------------------------------------------------------- the sentence


def test_the_recommendation_of_a_base_states_its_numbers_beside_the_papers_fill():
    rows = recommendation().set_index("base", drop=False)
    assert base_recommendation(rows.loc[1], "B") == (
        "**base 1**: 6 B reconnaissance drones film 80 % of its reach in 3.5 h (paper's fill, "
        "2 B: 7.9 h) and keep 1 252 days of stock (paper's fill 2 806)"
    )
    assert base_recommendation(rows.loc[3], "H") == (
        "**base 3**: 3 H reconnaissance drones film 80 % of its reach in 20.2 h (paper's fill, "
        "1 H: not within the horizon) and keep 40 days of stock (paper's fill 95)"
    )
    assert base_recommendation(rows.loc[2], "B") == (
        "**base 2**: the paper's fill, its 1 B reconnaissance drone does not film 80 % of its "
        f"reach within the horizon and it keeps 25 days of stock ({REASON_2})"
    )


def test_the_sentence_numbers_are_the_tables(tmp_path):
    """Every number of every base's part is read from its row of recommendation.csv."""
    table = through_csv(recommendation(), tmp_path / "recommendation.csv")
    text = recommendation_sentence(table, "paper", through_csv(container_mix(), tmp_path / "m.csv"))
    parts = dict(re.findall(r"\*\*base (\d)\*\*: (.*?)(?:;|\. The containers)", text))
    assert sorted(parts) == ["1", "2", "3"]  # in base order
    assert text.index("**base 1**") < text.index("**base 2**") < text.index("**base 3**")
    for row in table.itertuples():
        part = parts[str(row.base)]
        assert f"{int(row.flying_reconnaissance)} " in part
        assert f"{round(row.supporting_days):,} days".replace(",", " ") in part
        if row.mix:
            assert f"{row.hours_to_target:.1f} h" in part
            assert f"{int(row.paper_flying_reconnaissance)} " in part.split("paper's fill, ")[1]
            assert f"paper's fill {round(row.paper_supporting_days):,}".replace(",", " ") in part
    # base 2 is not in container_mix.csv: no drone type to name
    assert "its 1 reconnaissance drone does not film" in parts["2"]
    assert "6 B reconnaissance drones" in parts["1"] and "3 H reconnaissance drones" in parts["3"]


def test_the_sentence_says_which_fill_is_in_force_and_the_floor():
    table = recommendation()
    paper = recommendation_sentence(table, "paper", container_mix(), 30)
    assert paper.endswith("The containers ship the paper's fill (`fleet.fill: paper`).")
    assert "while keeping 30 days of stock and reaching every destination" in paper
    assert "films 80 % of the base's reach soonest" in paper
    chosen = recommendation_sentence(table, "recommended", container_mix())
    assert chosen.endswith("The containers ship the recommended mix (`fleet.fill: recommended`).")
    assert "while keeping the stock floor" in chosen
    assert fill_sentence("paper") == "The containers ship the paper's fill (`fleet.fill: paper`)."
    with pytest.raises(ValueError, match=r"fleet\.fill"):
        recommendation_sentence(table, "best", container_mix())
    assert recommendation_sentence(table.iloc[:0], "paper").startswith("No container mix")


def test_the_drone_type_comes_from_the_recommendation_when_it_names_it():
    table = recommendation().assign(reconnaissance_drone="Q")
    text = recommendation_sentence(table, "paper", container_mix())
    assert "6 Q reconnaissance drones" in text and "paper's fill, 2 Q: 7.9 h" in text


def test_reasons_text_is_one_bullet_per_base():
    assert reasons_text(recommendation()) == (
        f"- Base 1: {REASON_1}\n- Base 2: {REASON_2}\n"
        "- Base 3: films 80 % of the base's reach soonest (20.25 h)"
    )


# --------------------------------------------------------------------------- the tables


def test_container_mix_table_is_one_row_per_mix_with_the_tables_numbers(tmp_path):
    mixes = through_csv(container_mix(), tmp_path / "container_mix.csv")
    assert package_columns(mixes) == ["MED1", "MED2"]
    assert target_columns(mixes) == [
        (0.5, "hours_to_50"),
        (0.8, "hours_to_80"),
        (0.95, "hours_to_95"),
    ]
    table = container_mix_table(mixes)
    assert list(table["base"]) == [1, 1, 1, 3, 3]
    assert list(table["mix"]) == [
        "paper's fill",
        "+2 B",
        "+4 B (recommended)",
        "paper's fill",
        "+2 H (recommended)",
    ]
    assert list(table["flying reconnaissance"]) == ["2 B", "4 B", "6 B", "1 H", "3 H"]
    assert table.loc[2, "drones shipped"] == "8 B, 2 F"
    assert table.loc[2, "medical packages"] == "40 MED1, 20 MED2"
    assert list(table["supporting days"]) == ["2 806", "2 000", "1 252", "95", "40"]
    assert list(table["surge (x daily demand)"]) == ["3x", "3x", "3x", "1x", "none"]
    assert list(table["80 %: hours"]) == ["7.90", "5.10", "3.50", "not within 24 h", "20.25"]
    assert table.loc[2, "95 %: hours"] == "not within 24 h"
    assert table.loc[0, "95 %: hours"] == "15.80"
    assert list(table["sorties"]) == [12, 14, 16, 11, 13]
    assert list(table["reach filmed at the horizon (%)"]) == pytest.approx([90.0] * 5)
    assert "hours_to_80_all" not in " ".join(table.columns)


def test_bases_k_table_is_one_row_per_k_with_reach_and_hours(tmp_path):
    table = bases_k_table(through_csv(bases_k(), tmp_path / "bases_k.csv"))
    assert list(table["k"]) == ["1", "2 (chosen)"]
    assert list(table["out of reach"]) == ["CMC (33.37 km short), HIMA (2.04 km short)", "none"]
    assert list(table["delivery drones"]) == ["base 1: B", "base 1: B, base 2: F"]
    assert table.loc[1, "bases (lat, lon)"] == "(18.3572, -66.8031), (18.2000, -65.9000)"
    assert list(table["80 %: hours"]) == ["10.00", "6.00"]
    assert list(table["95 %: hours"]) == ["not within 24 h", "20.00"]
    assert list(table["deliveries left out"]) == [2, 0]
    assert list(table["island filmed at the horizon (%)"]) == pytest.approx([30.0, 50.0])
    assert list(table["reach filmed at the horizon (%)"]) == pytest.approx([90.0, 97.0])
    assert list(table["pools"]) == ["planned", "campaign"]


# --------------------------------------------------------------------------- the notebooks


def cell_source(notebook: str, cell_id: str) -> str:
    """The source of cell ``cell_id`` of notebooks/``notebook``.ipynb."""
    nb = nbformat.read(ROOT / "notebooks" / f"{notebook}.ipynb", as_version=4)
    return next(c.source for c in nb.cells if c.get("id") == cell_id)


def tradeoff_results(tmp_path) -> dict[str, str]:
    """results/tradeoffs of the hand-made tables under ``tmp_path`` (the CSVs and the figures
    of plot_tradeoffs), as the notebooks' parameters name them."""
    folder = tmp_path / "results" / "tradeoffs"
    folder.mkdir(parents=True)
    paths = {
        "container_mix_csv": folder / "container_mix.csv",
        "recommendation_csv": folder / "recommendation.csv",
        "bases_k_csv": folder / "bases_k.csv",
        "tradeoff_figures_dir": folder / "container_mix",
        "bases_k_png": folder / "bases_k.png",
    }
    container_mix().to_csv(paths["container_mix_csv"], index=False)
    recommendation().to_csv(paths["recommendation_csv"], index=False)
    bases_k().to_csv(paths["bases_k_csv"], index=False)
    container_mix_figures(container_mix(), 0.8, 30, HORIZON, paths["tradeoff_figures_dir"])
    plot_bases_k(bases_k(), (0.5, 0.8, 0.95), paths["bases_k_png"])
    return {name: str(path) for name, path in paths.items()}


def test_the_notebooks_declare_the_tradeoff_parameters():
    import papermill

    answer = set(papermill.inspect_notebook(str(ROOT / "notebooks" / "01_field_and_fleet.ipynb")))
    assert {"container_mix_csv", "recommendation_csv"} <= answer
    campaign = set(papermill.inspect_notebook(str(ROOT / "notebooks" / "05_campaign.ipynb")))
    assert {
        "container_mix_csv",
        "recommendation_csv",
        "bases_k_csv",
        "tradeoff_figures_dir",
        "bases_k_png",
    } <= campaign
    assert report.SECTIONS[-1] == "Trade-offs"


def test_the_tradeoff_cells_run_on_the_results(tmp_path):
    """The Answer's recommendation cell and the cells of section "Trade-offs" executed on the
    hand-made results: the sentences, the tables and every figure displayed."""
    from IPython.display import Image
    from pandas.io.formats.style import Styler

    shown, said = [], []
    fake = types.SimpleNamespace(**{name: getattr(report, name) for name in report.__all__})
    fake.say = said.append
    config = {
        "fleet": {"fill": "recommended"},
        "tradeoff": {"min_supporting_days": 30, "target": 0.8},
    }
    names = {
        **tradeoff_results(tmp_path),
        "os": os,
        "pd": pd,
        "report": fake,
        "display": shown.append,
        "config": config,
    }
    answer = cell_source("01_field_and_fleet", "answer-5")
    loads = cell_source("01_field_and_fleet", "01-02")
    assert "recommendation = pd.read_csv(recommendation_csv)" in loads
    assert "container_mix = pd.read_csv(container_mix_csv)" in loads
    read = {
        "recommendation": pd.read_csv(names["recommendation_csv"]),
        "container_mix": pd.read_csv(names["container_mix_csv"]),
    }
    # the Answer's cell after its bases table (whose tables are not built here)
    first, rest = answer.split("\n", 1)
    assert first.startswith("display(report.table(report.answer_bases_table(")
    exec(rest, {**names, **read})
    sentence = recommendation_sentence(
        read["recommendation"], "recommended", read["container_mix"], 30
    )
    assert said == [sentence]
    said.clear()
    for cell in ("campaign-13", "campaign-14"):
        exec(cell_source("05_campaign", cell), dict(names))
    assert said[0] == sentence
    assert said[1] == reasons_text(read["recommendation"])
    assert any("stock floor (30 days)" in text for text in said)
    images = [s for s in shown if isinstance(s, Image)]
    assert [image.alt for image in images] == [
        "base 1: hours to 80 % against days of stock",
        "base 3: hours to 80 % against days of stock",
        "hours, shares filmed and reach per number of bases",
    ]
    tables = [s.data for s in shown if isinstance(s, Styler)]
    assert tables[0].equals(container_mix_table(read["container_mix"]))
    assert tables[1].equals(bases_k_table(pd.read_csv(names["bases_k_csv"])))
    assert len(tables) == 2
