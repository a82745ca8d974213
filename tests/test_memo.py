"""The memo to HELP, Inc.'s CEO (docs/model.md section 14): a hand-made results folder of three
bases (every input CSV of rule write_memo, columns as the stages write them), the memo written
by run_memo and read back with pypdf (not the code that wrote it): at most two pages, addressed
to the CEO, every base named, the recommendation's and the delivery plan's numbers as in the
results files, a changed results file changing the memo, and too long a memo refused."""

from __future__ import annotations

import json
import re
import runpy
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pypdf
import pytest

from dronego.memo.compose import compose_memo
from dronego.memo.pdf import MAX_PAGES, MemoDoesNotFitError, fit, table_rows_text, wrap
from dronego.memo.run import MemoInputs, check_fill, read_tables, run_memo
from dronego.memo.tables import MemoParams, clock_text

from helpers import ROOT

SCRIPT = ROOT / "workflow" / "scripts" / "write_memo.py"

#: The toy run's bases: position and destinations. Base 2's PRCH is out of reach (a delivery
#: shortfall), HPS tight as planned and HIMA as flown; base 2 keeps the paper's fill.
BASES = {
    1: (18.3572, -66.8031, ["HPA"]),
    2: (18.3173, -66.1043, ["HIMA", "HPS", "PRCH"]),
    3: (18.3244, -65.6561, ["CMC"]),
}
TARGETS = (0.5, 0.8, 0.95)
HOURS = 72.0
PARAMS = MemoParams(
    name="toy-pr",
    fill="paper",
    targets=TARGETS,
    hours=HOURS,
    start="2017-09-21T06:00",
    timezone="America/Puerto_Rico",
    tight_margin_km=1.0,
    min_supporting_days=30.0,
    source="planner",
)
#: Per base: supporting days of the mixes 0..3 (0: the paper's fill) and the hours to 80 %.
MIX_DAYS = {1: [2806, 1870, 935, 20], 2: [351, 240, 120, 10], 3: [1710, 1140, 570, 25]}
MIX_HOURS_80 = {1: [10.47, 7.31, 5.92, 5.10], 2: [34.61, 25.02, 20.40, 18.75], 3: [2.93, 2.13]}


def mix_rows(base: int) -> list[dict]:
    """container_mix.csv's rows of ``base``: four mixes (base 3: two hours, then NaN)."""
    rows = []
    for mix, days in enumerate(MIX_DAYS[base]):
        h80 = MIX_HOURS_80[base][mix] if mix < len(MIX_HOURS_80[base]) else np.nan
        flying = 2 + 2 * mix
        rows.append(
            {
                "base": base, "mix": mix, "paper": mix == 0, "recommended": False,
                "reconnaissance_drone": "B", "extra_drones": 2 * mix,
                "flying_reconnaissance": flying, "shipped_drones": f"B:{2 * flying};H:2",
                "drone_B": 2 * flying, "drone_H": 2, "MED1": days, "MED2": 0, "MED3": days // 2,
                "fill_ratio": 0.95, "supporting_days": float(days), "stock_floor_days": 30.0,
                "keeps_floor": days >= 30, "delivery_sorties_per_day": 2,
                "surge_multiple": 12 - mix, "shortfalls": int(base == 2),
                "reaches_all": base != 2, "sorties": 30 + 5 * mix,
                "hours_to_50": h80 / 2, "hours_to_80": h80, "hours_to_95": np.nan,
                "clock_to_50": "", "clock_to_80": "", "clock_to_95": "",
                "share": 0.9, "hours_to_50_all": 6.0, "hours_to_80_all": 30.0,
                "hours_to_95_all": np.nan, "share_all": 0.93, "hours": HOURS,
            }
        )  # fmt: skip
    return rows


def tradeoff_tables() -> tuple[pd.DataFrame, pd.DataFrame]:
    """container_mix.csv and recommendation.csv: per base the mix that films 80 % soonest of
    those that keep the floor and reach every destination (none at base 2: the paper's)."""
    mix = pd.DataFrame([r for b in BASES for r in mix_rows(b)])
    recs = []
    for base, own in mix.groupby("base"):
        ok = own[own["keeps_floor"] & own["reaches_all"] & own["hours_to_80"].notna()]
        best = ok.sort_values("hours_to_80").iloc[0] if len(ok) else own.iloc[0]
        mix.loc[best.name, "recommended"] = True
        paper = own.iloc[0]
        reason = (
            f"films 80 % of the base's reach soonest ({best['hours_to_80']:.2f} h) of the "
            f"{len(ok)} mixes that keep 30 days of stock and reach every destination"
            if len(ok)
            else "no mix keeps 30 days of stock and reaches every destination: the paper's fill"
        )
        recs.append(
            {
                "base": base, "mix": best["mix"], "extra_drones": best["extra_drones"],
                "flying_reconnaissance": best["flying_reconnaissance"],
                "shipped_drones": best["shipped_drones"],
                "supporting_days": best["supporting_days"],
                "surge_multiple": best["surge_multiple"], "target": 0.8,
                "hours_to_target": best["hours_to_80"],
                "paper_flying_reconnaissance": paper["flying_reconnaissance"],
                "paper_supporting_days": paper["supporting_days"],
                "paper_surge_multiple": paper["surge_multiple"],
                "paper_hours_to_target": paper["hours_to_80"], "reason": reason,
            }
        )  # fmt: skip
    return mix, pd.DataFrame(recs)


def bases_k_table() -> pd.DataFrame:
    """bases_k.csv: k = 1, 2, 3 (3 chosen)."""
    rows = []
    for k, out, h80, island in [(1, "CMC;HIMA;HPA", np.nan, 0.2), (2, "CMC;PRCH", 40.5, 0.33),
                                (3, "", 30.06, 0.412)]:  # fmt: skip
        rows.append(
            {
                "k": k, "chosen": k == 3, "bases": "(18.3572, -66.8031)",
                "delivery_drones": "1:B", "reaches_all": not out,
                "n_unreachable": len(out.split(";")) if out else 0, "unreachable": out,
                "shortfall_km": 1.0, "shortfalls": "", "delivery_shortfalls": 0,
                "sorties": 90, "hours_to_50": 6.5 * k, "hours_to_80": h80,
                "hours_to_95": np.nan, "clock_to_50": "", "clock_to_80": "", "clock_to_95": "",
                "share": 0.9, "reach_importance": 14000.0, "island_share": island,
                "hours": HOURS, "pools": "campaign",
            }
        )  # fmt: skip
    return pd.DataFrame(rows)


def stage_tables(paper: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """bases.csv, base_destinations.csv, containers.csv and fleet.csv of the toy (the
    containers packed with the ``paper`` rows of container_mix)."""
    bases, assign, containers, fleet = [], [], [], []
    for base, (lat, lon, dests) in BASES.items():
        bases.append({"base": base, "lat": lat, "lon": lon, "k": 3, "delivery_drone": "B"})
        for d in dests:
            out = d == "PRCH"
            margin = -1.38 if out else (0.40 if d == "HPS" else 4.62)
            assign.append(
                {
                    "destination": d, "base": base, "distance_km": 12.34, "straight_km": 12.0,
                    "delivery_drone": "B", "sorties": 1, "margin_round_trip_km": margin,
                    "shortfall_km": 1.38 if out else 0.0, "tight": d == "HPS",
                    "status": "out of reach by 1.38 km with drone B (round_trip)" if out
                    else ("reachable (tight: 0.40 km margin)" if d == "HPS" else "reachable"),
                }
            )  # fmt: skip
        p = paper[paper["base"] == base].iloc[0]
        containers.append(
            {
                "base": base, "destinations": ";".join(dests), "MED1_per_day": 1.0,
                "MED2_per_day": 0.0, "MED3_per_day": 1.0, "MED1": p["MED1"], "MED2": 0,
                "MED3": p["MED3"], "drone_B": p["drone_B"], "drone_H": 2, "unplaced_drones": "",
                "fill_ratio": 0.928, "supporting_days": p["supporting_days"],
            }
        )  # fmt: skip
        fleet += [
            {"base": base, "drone": "B", "role": "delivery+reconnaissance", "count": 4},
            {"base": base, "drone": "H", "role": "tethered", "count": 2},
        ]
    frames = [bases, assign, containers, fleet]
    names = ["bases", "assignment", "containers", "fleet"]
    return dict(zip(names, map(pd.DataFrame, frames), strict=True))


#: The stock-out date and surge multiple (smallest over the days) of each base.
STOCK_OUT = {1: "2025-05-28", 2: "2018-09-07", 3: "2022-05-28"}
SURGE = {1: 12, 2: 2, 3: 19}


def delivery_tables() -> tuple[pd.DataFrame, pd.DataFrame]:
    """results/delivery/summary.csv (three days per base; the surge smallest on day 2) and
    schedule.csv (one sortie per destination in reach and day)."""
    summary, schedule = [], []
    for base, (_, _, dests) in BASES.items():
        for day in (1, 2, 3):
            date = f"2017-09-{20 + day}"
            summary.append(
                {
                    "base": base, "day": day, "date": date, "delivery_drone": "B", "drones": 1,
                    "shared": True, "sorties": len(dests), "drone_hours": 0.5746,
                    "first_takeoff_local": f"{date}T06:00:00-04:00",
                    "latest_landing_local": f"{date}T06:34:28-04:00", "worst_margin_km": 0.4,
                    "surge_multiple": SURGE[base] + (0 if day == 2 else 3),
                    "supporting_days": float(MIX_DAYS[base][0]),
                    "stock_out_date": STOCK_OUT[base],
                    "shortfalls": "PRCH:1.38" if base == 2 else "",
                }
            )  # fmt: skip
            for d in dests:
                if d != "PRCH":
                    # HIMA: planned with room to spare, flown tight on day 3
                    margin = 0.40 if d == "HPS" else (0.75 if (d, day) == ("HIMA", 3) else 4.6179)
                    schedule.append(
                        {"day": day, "base": base, "destination": d, "margin_km": margin}
                    )
    return pd.DataFrame(summary), pd.DataFrame(schedule)


def campaign_table() -> pd.DataFrame:
    """results/campaign/summary.csv: planner rows (95 % not reached over all bases) and a walk
    row that the memo must not read."""
    rows = []
    for source, scope, h50, h80, h95, share in [
        ("planner", "all", 6.664, 30.0624, np.nan, 0.9324),
        ("planner", "base 1", 4.9498, 10.466, np.nan, 0.94),
        ("planner", "base 2", 9.5151, 34.6118, np.nan, 0.9183),
        ("planner", "base 3", 1.3286, 2.9339, 5.9186, 0.9846),
        ("planner", "island", np.nan, np.nan, np.nan, 0.4121),
        ("walk", "all", np.nan, np.nan, np.nan, 0.0571),
    ]:
        clock = {
            f"clock_to_{t}": "" if np.isnan(h) else (pd.Timestamp("2017-09-21T06:00-04:00")
                                                     + pd.Timedelta(hours=h)).isoformat()
            for t, h in [(50, h50), (80, h80), (95, h95)]
        }  # fmt: skip
        rows.append(
            {
                "source": source, "scope": scope, "importance": 1.0, "sorties": 93,
                "flown_km": 4236.3, "hours": HOURS, "share_filmed_before": 0.0, "share": share,
                "hours_to_50": h50, "hours_to_80": h80, "hours_to_95": h95, **clock,
            }
        )  # fmt: skip
    return pd.DataFrame(rows)


def write_results(folder: Path, no_fly: bool = False) -> MemoInputs:
    """Write the toy's results files under ``folder`` (the workflow's layout) and return the
    memo's inputs."""
    mix, rec = tradeoff_tables()
    summary, schedule = delivery_tables()
    frames = {
        "tradeoffs/container_mix.csv": mix,
        "tradeoffs/recommendation.csv": rec,
        "tradeoffs/bases_k.csv": bases_k_table(),
        "delivery/summary.csv": summary,
        "delivery/schedule.csv": schedule,
        "campaign/summary.csv": campaign_table(),
    }
    stages = stage_tables(mix[mix["paper"]])
    for name, path in [
        ("bases", "bases/bases.csv"),
        ("assignment", "bases/base_destinations.csv"),
        ("containers", "containers/containers.csv"),
        ("fleet", "fleet/fleet.csv"),
    ]:
        frames[path] = stages[name]  # fmt: skip
    for path, frame in frames.items():
        (folder / path).parent.mkdir(parents=True, exist_ok=True)
        frame.to_csv(folder / path, index=False)
    zones = []
    if no_fly:
        zones = [folder / "no_fly.geojson"]
        zones[0].write_text(json.dumps(NO_FLY))
    r = folder
    return MemoInputs(
        container_mix=r / "tradeoffs/container_mix.csv",
        recommendation=r / "tradeoffs/recommendation.csv",
        bases_k=r / "tradeoffs/bases_k.csv",
        bases=r / "bases/bases.csv",
        assignment=r / "bases/base_destinations.csv",
        containers=r / "containers/containers.csv",
        fleet=r / "fleet/fleet.csv",
        delivery_summary=r / "delivery/summary.csv",
        delivery_schedule=r / "delivery/schedule.csv",
        campaign_summary=r / "campaign/summary.csv",
        no_fly=zones,
    )


def square(lon: float, lat: float, name: str) -> dict:
    ring = [[lon, lat], [lon + 0.01, lat], [lon + 0.01, lat + 0.01], [lon, lat + 0.01], [lon, lat]]
    return {
        "type": "Feature",
        "properties": {"name": name},
        "geometry": {"type": "Polygon", "coordinates": [ring]},
    }


NO_FLY = {
    "type": "FeatureCollection",
    "features": [square(-66.5, 18.2, "airport"), square(-66.0, 18.4, "stadium")],
}


def pdf_text(path: Path) -> tuple[int, str]:
    """The PDF's number of pages and its text, whitespace collapsed (pypdf)."""
    reader = pypdf.PdfReader(path)
    text = " ".join(page.extract_text() for page in reader.pages)
    return len(reader.pages), re.sub(r"\s+", " ", text)


def write_memo(folder: Path, inputs: MemoInputs, params: MemoParams = PARAMS):
    """run_memo into ``folder``/memo; returns (pages, markdown, PDF text)."""
    md, pdf = folder / "memo" / "memo.md", folder / "memo" / "memo.pdf"
    pages = run_memo(inputs, params, md, pdf)
    count, text = pdf_text(pdf)
    assert count == pages
    return pages, md.read_text(), text


@pytest.fixture(scope="module")
def memo(tmp_path_factory):
    """The toy's memo (no-fly zones in force): its inputs, pages, markdown and PDF text. The
    files are shared by the module's tests: a test that changes one writes its own folder."""
    folder = tmp_path_factory.mktemp("memo")
    inputs = write_results(folder / "results", no_fly=True)
    return (inputs, *write_memo(folder, inputs))


def test_the_memo_is_at_most_two_pages_to_the_ceo_and_names_every_base(memo):
    _, pages, md, text = memo
    assert 1 <= pages <= MAX_PAGES
    for needle in ("To: the CEO, HELP, Inc.", "From:", "Subject:", "21 September 2017"):
        assert needle in text, needle
        assert needle in md.replace("**", ""), needle
    for base, (lat, lon, dests) in BASES.items():
        assert f"Base {base}:" in text
        assert f"{lat:.4f}" in text and f"{lon:.4f}" in text
        for d in dests:
            assert d in text
    for section in range(1, 7):
        assert f"## {section}. " in md


def test_the_recommendation_numbers_are_those_of_the_tradeoff_files(memo):
    inputs, _, md, text = memo
    rec = pd.read_csv(inputs.recommendation)
    mix = pd.read_csv(inputs.container_mix)
    for r in rec.itertuples():
        rows = [line for line in md.splitlines() if line.startswith(f"| {r.base} | ")]
        recommended = next(line for line in rows if "recommended (mix" in line)
        assert f"recommended (mix {r.mix})" in text
        assert f"| {r.flying_reconnaissance} |" in recommended
        assert f"| {r.supporting_days:.0f} |" in recommended
        assert f"| {r.hours_to_target:.2f} |" in recommended
        paper = next(line for line in rows if "paper" in line)
        assert f"| {r.paper_supporting_days:.0f} |" in paper
        assert f"| {r.paper_hours_to_target:.2f} |" in paper
        for value in (f"{r.hours_to_target:.2f}", f"{r.supporting_days:.0f}"):
            assert value in text
        assert r.reason in text
    largest = mix.sort_values("extra_drones").groupby("base").tail(1)
    for r in largest.itertuples():
        row = next(
            line for line in md.splitlines() if f"| {r.base} | largest (mix {r.mix})" in line
        )
        assert f"| {r.flying_reconnaissance} |" in row and f"| {r.supporting_days:.0f} |" in row
    # base 3's largest mix films 80 % not within the horizon; base 2 keeps the paper's fill
    assert "| 3 | largest (mix 3) |" in md and f"not within {HOURS:g} h" in md
    assert "| 2 | paper, recommended (mix 0) |" in md


def test_the_delivery_plan_and_filming_times_are_those_of_the_summaries(memo):
    inputs, _, md, text = memo
    summary = pd.read_csv(inputs.delivery_summary)
    for base, own in summary.groupby("base"):
        row = next(line for line in md.splitlines() if line.startswith(f"| {base} | B (films"))
        assert f"| {own['surge_multiple'].min()}x |" in row
        assert STOCK_OUT[base] in row and STOCK_OUT[base] in text
    campaign = pd.read_csv(inputs.campaign_summary)
    everything = campaign[(campaign["source"] == "planner") & (campaign["scope"] == "all")].iloc[0]
    assert f"{everything['hours_to_80']:.2f} h" in text
    assert clock_text(everything["clock_to_80"]) in text
    assert f"95 % not within the {HOURS:g} h horizon" in text
    assert "41.2 %" in text  # the island's share at the horizon
    assert not re.search(r"(?<![\d.])5\.7 %", text)  # the walk's share is not the planner's


def test_the_warnings_name_tight_unreached_shortfalls_and_no_fly(memo):
    _, _, md, text = memo
    warnings = md.split("## 6. Warnings")[1]
    assert "HIMA (base 2, 0.75 km to spare), HPS (base 2, 0.40 km to spare)." in warnings
    assert "PRCH (base 2: out of reach by 1.38 km" in warnings
    assert "PRCH from base 2 (1.38 km short)" in warnings
    assert "2 polygons (airport, stadium)" in warnings
    assert "2 polygons (airport, stadium)" in text


def test_a_changed_results_file_changes_the_memo(memo, tmp_path):
    _, _, md, text = memo
    inputs = write_results(tmp_path / "results", no_fly=True)
    rec = pd.read_csv(inputs.recommendation)
    rec.loc[rec["base"] == 1, "supporting_days"] = 1234.0
    rec.to_csv(inputs.recommendation, index=False)
    summary = pd.read_csv(inputs.delivery_summary)
    summary.loc[summary["base"] == 3, "stock_out_date"] = "2021-01-02"
    summary.to_csv(inputs.delivery_summary, index=False)
    _, md2, text2 = write_memo(tmp_path / "again", inputs)
    assert md2 != md and text2 != text
    for new in ("| 1234 |", "2021-01-02"):
        assert new in md2 and new not in md
    assert "1234" in text2 and "2021-01-02" in text2 and STOCK_OUT[3] not in text2


def test_the_fill_in_force_sets_the_flying_drones_of_section_1(memo, tmp_path):
    inputs, _, md, _ = memo
    section = md.split("## 1.")[1].split("## 2.")[0]
    assert "| 1 | 4 B, 2 H | 2 |" in section and "fleet.fill: paper" in section
    params = replace(PARAMS, fill="recommended", start=None)
    _, md2, text2 = write_memo(tmp_path / "recommended", inputs, params)
    section = md2.split("## 1.")[1].split("## 2.")[0]
    rec = pd.read_csv(inputs.recommendation).set_index("base")
    assert f"| 1 | 4 B, 2 H | {rec.loc[1, 'flying_reconnaissance']} |" in section
    assert "fleet.fill: recommended" in section and "Date:" not in text2


def test_no_no_fly_zone_reads_none(tmp_path):
    inputs = write_results(tmp_path / "results")
    _, md, _ = write_memo(tmp_path, inputs)
    assert "No-fly zones in force: none." in md.replace("**", "")


def test_too_long_a_memo_raises_and_writes_nothing(tmp_path):
    inputs = write_results(tmp_path / "results")
    many = {b: (18.0 + b / 100, -66.0, [f"D{b}"]) for b in range(1, 41)}
    tables = read_tables(inputs)
    bases = pd.DataFrame(
        [
            {"base": b, "lat": lat, "lon": lon, "delivery_drone": "B"}
            for b, (lat, lon, _) in many.items()
        ]
    )
    assignment = pd.DataFrame(
        [{"destination": d[0], "base": b, "distance_km": 1.0, "tight": False, "status": "reachable"}
         for b, (_, _, d) in many.items()]
    )  # fmt: skip
    containers = pd.concat([tables.containers.iloc[[0]].assign(base=b) for b in many])
    long = replace(tables, bases=bases, assignment=assignment, containers=containers)
    text = compose_memo(long, PARAMS)
    with pytest.raises(MemoDoesNotFitError, match="does not fit in 2 pages"):
        fit(text)
    # through run_memo: nothing is written
    pd.concat([tables.containers.iloc[[0]].assign(base=b) for b in many]).to_csv(
        inputs.containers, index=False
    )
    bases.to_csv(inputs.bases, index=False)
    assignment.to_csv(inputs.assignment, index=False)
    md, pdf = tmp_path / "memo" / "memo.md", tmp_path / "memo" / "memo.pdf"
    with pytest.raises(MemoDoesNotFitError):
        run_memo(inputs, PARAMS, md, pdf)
    assert not md.exists() and not pdf.exists()


def test_wrap_keeps_lines_within_the_width_and_tables_align_numbers_right():
    words = "the drones film eighty percent of the roads within reach " * 8
    lines = wrap(words, 200.0, 10.0)
    assert " ".join(lines) == words.strip() and len(lines) > 3
    from dronego.memo.pdf import text_width_pt

    assert all(text_width_pt(line, "DejaVu Sans", 10.0) <= 200.0 for line in lines)
    # a unit stays with its number: no line starts with "%" or "h"
    for width in (60.0, 75.0, 90.0, 110.0):
        units = wrap("the drones film 80 % in 6.66 h, " * 12, width, 10.0)
        assert not [line for line in units if line.split()[0] in {"%", "h,"}], width
    rows = table_rows_text([["base", "days"], ["1", "2806"], ["22", "35"]])
    assert rows == ["base  days", "   1  2806", "  22    35"]


def test_a_container_not_packed_with_the_fill_in_force_is_logged(tmp_path, caplog):
    tables = read_tables(write_results(tmp_path / "results"))
    assert check_fill(tables, PARAMS) == []
    found = check_fill(tables, replace(PARAMS, fill="recommended"))
    assert [f.split(":")[0] for f in found] == ["base 1", "base 3"]  # base 2 keeps the paper's
    assert "base 1: the container holds 2806 days of stock" in caplog.text


@pytest.mark.parametrize("no_fly", [False, True])
def test_the_workflow_script_writes_the_memo_from_the_rule_names(tmp_path, no_fly):
    """workflow/scripts/write_memo.py with rule write_memo's input, params, output and log
    names; no_fly as the rule gives it: [] or [path]."""
    from snakemake.iocontainers import Namedlist

    inputs = write_results(tmp_path / "results", no_fly=no_fly)
    names = {k: str(v) for k, v in inputs.__dict__.items() if k != "no_fly"}
    params = {**PARAMS.__dict__, "targets": list(TARGETS)}
    out = {"md": str(tmp_path / "memo" / "memo.md"), "pdf": str(tmp_path / "memo" / "memo.pdf")}
    snakemake = type(
        "Snakemake",
        (),
        {
            "input": Namedlist(fromdict={**names, "no_fly": [str(p) for p in inputs.no_fly]}),
            "output": Namedlist(fromdict=out),
            "params": Namedlist(fromdict=params),
            "log": Namedlist(fromdict={"log": str(tmp_path / "write_memo.log")}),
        },
    )()
    runpy.run_path(str(SCRIPT), init_globals={"snakemake": snakemake})
    pages, text = pdf_text(Path(out["pdf"]))
    assert pages <= MAX_PAGES and "HELP, Inc." in text
    zones = "2 polygons (airport, stadium)" if no_fly else "No-fly zones in force: none"
    assert zones in text and zones in Path(out["md"]).read_text().replace("**", "")


def test_paginate_keeps_a_table_whole_and_never_overfills_a_page():
    from dronego.memo.pdf import Line, paginate

    height = 10 * Line("p", 10.0).advance + 1.0  # ten lines a page
    para = [Line("p", 10.0) for _ in range(8)]
    table = [*(Line("t", 10.0, keep=True) for _ in range(5)), Line("t", 10.0)]
    assert [len(p) for p in paginate(para + table, height)] == [8, 6]  # the table moves whole
    long = [*(Line("t", 10.0, keep=True) for _ in range(25)), Line("t", 10.0)]
    pages = paginate(long, height)
    assert [len(p) for p in pages] == [10, 10, 6]  # longer than a page: breaks where full
    assert all(sum(line.advance for line in p) <= height for p in pages)
