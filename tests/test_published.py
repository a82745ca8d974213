"""The published figures cannot drift: docs/results.md and README's headline table must be
what the generator (dronego.published) makes of the committed figures, docs/results.json, and
the generator must read a real run's results (the shared run of config/test.yaml)."""

from __future__ import annotations

import json
import re
import shutil

import pandas as pd
import pytest

from dronego.published.__main__ import main
from dronego.published.collect import collect_figures
from dronego.published.render import headline, quoted_block, results_markdown

from helpers import ROOT

FIGURES = ROOT / "docs" / "results.json"


@pytest.fixture(scope="module")
def figures():
    return json.loads(FIGURES.read_text())


def test_results_md_is_what_the_committed_figures_make(figures):
    assert (ROOT / "docs" / "results.md").read_text() == results_markdown(figures), (
        "docs/results.md differs from what docs/results.json makes: run `make reproduce`, "
        "or `python -m dronego.published` to render it again"
    )


def test_readme_quotes_the_headline_table_of_the_committed_figures(figures):
    assert quoted_block((ROOT / "README.md").read_text()) == headline(figures), (
        "README.md's headline table differs from what docs/results.json makes"
    )


def test_the_figures_are_of_the_reproducible_run(figures):
    assert figures["run"] == "make reproduce"
    plan = [r for r in figures["campaign"] if r["source"] == "planner" and r["scope"] == "all"]
    assert plan[0]["hours"] == 72  # config/reproduce.yaml's campaign horizon


def test_a_changed_number_in_the_readme_is_found(tmp_path, figures):
    """The check in --check mode, on copies: unchanged documents pass; one digit changed in
    the README's headline fails, naming the README."""
    for name in ("README.md", "docs/results.md", "docs/results.json"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / name, tmp_path / name)
    args = ["--check", "--figures", str(tmp_path / "docs/results.json")]
    args += ["--doc", str(tmp_path / "docs/results.md"), "--readme", str(tmp_path / "README.md")]
    assert main(args) == 0
    readme = (tmp_path / "README.md").read_text()
    block = quoted_block(readme)
    number = re.search(r"\d+\.\d h", block).group(0)
    changed = number.replace(number[0], str((int(number[0]) + 1) % 10), 1)
    (tmp_path / "README.md").write_text(readme.replace(block, block.replace(number, changed, 1)))
    assert main(args) == 1


@pytest.mark.e2e
def test_the_generator_reads_a_run(shared_run):
    """Collected from the shared run, the figures equal the result files read here directly,
    and render into both documents."""
    results = shared_run / "results"
    figures = collect_figures(results, "test run")
    summary = pd.read_csv(results / "campaign/summary.csv")
    row = summary[(summary["source"] == "planner") & (summary["scope"] == "all")].iloc[0]
    plan = [r for r in figures["campaign"] if r["source"] == "planner" and r["scope"] == "all"]
    assert plan[0]["hours_to_50"] == pytest.approx(row["hours_to_50"], abs=0.05)
    assert plan[0]["sorties"] == row["sorties"]
    bases = pd.read_csv(results / "bases/bases.csv")
    assert [b["base"] for b in figures["bases"]["bases"]] == bases["base"].tolist()
    assert (
        figures["field"]["land_cells"]
        == json.loads((results / "field/summary.json").read_text())["land_cells"]
    )
    json.dumps(figures)  # JSON-ready
    text = results_markdown(figures)
    assert "## Campaign" in text and "test run" in headline(figures)
