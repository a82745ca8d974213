"""Tables and computed sentences of the trade-offs (docs/model.md section 14): the recommended
container mix of each base beside the paper's fill and the fill in force (the Answer, notebook
01_field_and_fleet), and the tables of the sweep of container mixes and of the numbers of bases
k (section "Trade-offs", notebook 05_campaign), read from results/tradeoffs/recommendation.csv,
container_mix.csv and bases_k.csv."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

import pandas as pd

#: The containers' fills ``fleet.fill`` may ship, and how the report names them.
FILLS = {"paper": "the paper's fill", "recommended": "the recommended mix"}

#: Columns of results/tradeoffs/container_mix.csv that are not package counts (besides the
#: families ``drone_<type>``, ``hours_to_<t>``, ``clock_to_<t>``, ``share*``).
MIX_FIXED = frozenset(
    {
        "base",
        "mix",
        "paper",
        "recommended",
        "reconnaissance_drone",
        "extra_drones",
        "flying_reconnaissance",
        "shipped_drones",
        "fill_ratio",
        "supporting_days",
        "stock_floor_days",
        "keeps_floor",
        "delivery_sorties_per_day",
        "surge_multiple",
        "shortfalls",
        "reaches_all",
        "sorties",
        "hours",
    }
)
_HOURS = re.compile(r"^hours_to_(\d+)$")


def _flag(value: object) -> bool:
    """A boolean read from CSV (``True``/``False``, 1/0 or their text)."""
    return str(value).strip().lower() in ("true", "1", "1.0", "yes")


def _finite(value: object) -> bool:
    """Whether ``value`` is a finite number."""
    try:
        return math.isfinite(float(value))
    except (TypeError, ValueError):
        return False


def percent(target: float) -> str:
    """A target share as text: 0.8 -> ``80 %``."""
    return f"{round(100 * float(target))} %"


def days_text(days: object) -> str:
    """Days of stock as a whole number with a space between thousands (``1 252``); ``-``
    where not a finite number."""
    if not _finite(days):
        return "-"
    return f"{round(float(days)):,}".replace(",", " ")


def hours_text(hours: object, digits: int = 1) -> str:
    """Hours as ``3.5 h``; ``not within the horizon`` where NaN."""
    return f"{float(hours):.{digits}f} h" if _finite(hours) else "not within the horizon"


def drones_text(items: object) -> str:
    """``B:8;H:2`` (shipped_drones) as ``8 B, 2 H``; '' for none."""
    if not isinstance(items, str) or not items.strip():
        return ""
    pairs = (item.split(":") for item in items.split(";") if item.strip())
    return ", ".join(f"{int(float(n))} {name}" for name, n in pairs)


def target_columns(table: pd.DataFrame) -> list[tuple[float, str]]:
    """The target shares of a trade-off table and their columns, ``[(0.8, "hours_to_80")]``,
    from its ``hours_to_<t>`` columns (those of the base's or the k bases' reach, not
    ``_all``), in the table's order."""
    return [
        (int(m.group(1)) / 100, c) for c in table.columns if (m := _HOURS.match(str(c))) is not None
    ]


def package_columns(table: pd.DataFrame) -> list[str]:
    """The package columns of results/tradeoffs/container_mix.csv (MED1, ...): every column
    that is none of :data:`MIX_FIXED` nor of the families ``drone_<type>``, ``hours_to_<t>``,
    ``clock_to_<t>`` and ``share*``, in the table's order."""
    families = ("drone_", "hours_to_", "clock_to_", "share")
    return [c for c in table.columns if c not in MIX_FIXED and not str(c).startswith(families)]


def _reconnaissance_drone(row: pd.Series, container_mix: pd.DataFrame | None) -> str:
    """The reconnaissance drone type of a recommendation.csv row: its own
    ``reconnaissance_drone`` when it has one, else that of its base in ``container_mix``
    (container_mix.csv), else ''."""
    if isinstance(row.get("reconnaissance_drone"), str):
        return str(row["reconnaissance_drone"])
    if container_mix is not None and "reconnaissance_drone" in container_mix.columns:
        own = container_mix[container_mix["base"].astype(int) == int(row["base"])]
        if len(own):
            return str(own["reconnaissance_drone"].iloc[0])
    return ""


def _drones(count: object, drone: str) -> str:
    """``6 B reconnaissance drones`` (``6 reconnaissance drones`` without a type)."""
    n = int(float(count))
    return f"{n} {drone + ' ' if drone else ''}reconnaissance drone{'s' if n != 1 else ''}"


def base_recommendation(row: pd.Series, drone: str = "") -> str:
    """The recommendation of one base (a row of results/tradeoffs/recommendation.csv; ``drone``
    its reconnaissance drone type): its flying reconnaissance drones, the hours to the target
    share of its reach and the days of stock it keeps, beside the paper's fill's; where the
    paper's fill is the recommendation, that and the row's reason."""
    share = percent(row["target"])
    hours, days = float(row["hours_to_target"]), row["supporting_days"]
    one = int(float(row["flying_reconnaissance"])) == 1
    films = (
        f"film{'s' if one else ''} {share} of its reach in {hours_text(hours)}"
        if _finite(hours)
        else f"{'does' if one else 'do'} not film {share} of its reach within the horizon"
    )
    head = f"**base {int(row['base'])}**"
    if int(row["mix"]) == 0:
        reason = str(row.get("reason", "")).strip().rstrip(".")
        why = f" ({reason})" if reason and reason != "nan" else ""
        return (
            f"{head}: the paper's fill, its {_drones(row['flying_reconnaissance'], drone)} "
            f"{films} and it keeps {days_text(days)} days of stock{why}"
        )
    paper = f"{int(float(row['paper_flying_reconnaissance']))} {drone}".strip()
    return (
        f"{head}: {_drones(row['flying_reconnaissance'], drone)} {films} (paper's fill, "
        f"{paper}: {hours_text(row['paper_hours_to_target'])}) and keep{'s' if one else ''} "
        f"{days_text(days)} days "
        f"of stock (paper's fill {days_text(row['paper_supporting_days'])})"
    )


def fill_sentence(fill: str) -> str:
    """Which fill the containers ship (``fleet.fill``: paper or recommended)."""
    if fill not in FILLS:
        raise ValueError(f"fleet.fill is {fill!r}, not one of {', '.join(FILLS)}")
    return f"The containers ship {FILLS[fill]} (`fleet.fill: {fill}`)."


def recommendation_sentence(
    recommendation: pd.DataFrame,
    fill: str,
    container_mix: pd.DataFrame | None = None,
    min_supporting_days: float | None = None,
) -> str:
    """The recommended container mix of every base (results/tradeoffs/recommendation.csv, one
    row per base) beside the paper's fill (:func:`base_recommendation`: flying reconnaissance
    drones, hours to the target share of the base's reach, days of stock), then which fill the
    containers ship (``fill``, fleet.fill; :func:`fill_sentence`). The drone type is taken from
    ``container_mix`` (container_mix.csv) when recommendation.csv does not name it; the stock
    floor ``min_supporting_days`` (days, tradeoff.min_supporting_days) is named when given."""
    if recommendation.empty:
        return f"No container mix was compared. {fill_sentence(fill)}"
    rows = recommendation.sort_values("base", kind="stable")
    share = percent(rows["target"].iloc[0])
    floor = (
        f"{float(min_supporting_days):g} days of stock"
        if min_supporting_days is not None
        else "the stock floor"
    )
    parts = [
        base_recommendation(row, _reconnaissance_drone(row, container_mix))
        for _, row in rows.iterrows()
    ]
    return (
        f"**Recommended container mix** (the one that films {share} of the base's reach "
        f"soonest while keeping {floor} and reaching every destination; docs/model.md section "
        f"14): {'; '.join(parts)}. {fill_sentence(fill)}"
    )


def reasons_text(recommendation: pd.DataFrame) -> str:
    """Why each base's mix was chosen (recommendation.csv ``reason``), one bullet per base."""
    rows = recommendation.sort_values("base", kind="stable")
    return "\n".join(f"- Base {int(r.base)}: {str(r.reason).strip()}" for r in rows.itertuples())


def _hours_cells(row: pd.Series, targets: Sequence[tuple[float, str]], hours: object) -> dict:
    """The hours to each target of a trade-off row as text (``3.50``; ``not within <h> h``)."""
    missing = f"not within {float(hours):g} h" if _finite(hours) else "not within the horizon"
    return {
        f"{percent(t)}: hours": f"{float(row[c]):.2f}" if _finite(row[c]) else missing
        for t, c in targets
    }


def mix_name(row: pd.Series) -> str:
    """A mix of container_mix.csv: ``paper's fill`` (mix 0) or ``+4 B`` (the drones it adds),
    ``(recommended)`` after the recommended one."""
    if _flag(row["paper"]):
        name = "paper's fill"
    else:
        name = f"+{int(float(row['extra_drones']))} {row['reconnaissance_drone']}"
    return name + (" (recommended)" if _flag(row["recommended"]) else "")


def container_mix_table(table: pd.DataFrame) -> pd.DataFrame:
    """One row per (base, mix) of results/tradeoffs/container_mix.csv for display: the mix
    (:func:`mix_name`), its flying reconnaissance drones, the drones and packages shipped, the
    fill ratio, the days of stock (supporting days) and whether they keep the stock floor, the
    surge capacity (x the daily demand), the destinations the deliveries leave out, the
    campaign's sorties, the hours from campaign.start to each target share of the base's reach
    (text: 2 decimals, or ``not within <hours> h``) and the share of its reach filmed at the
    horizon (%)."""
    packages = package_columns(table)
    targets = target_columns(table)
    rows = []
    for _, r in table.sort_values(["base", "mix"], kind="stable").iterrows():
        row = {
            "base": int(r["base"]),
            "mix": mix_name(r),
            "flying reconnaissance": f"{int(float(r['flying_reconnaissance']))} "
            f"{r['reconnaissance_drone']}",
            "drones shipped": drones_text(r["shipped_drones"]),
            "medical packages": ", ".join(f"{int(float(r[p]))} {p}" for p in packages),
            "fill ratio": float(r["fill_ratio"]),
            "supporting days": days_text(r["supporting_days"]),
            "keeps the floor": "yes" if _flag(r["keeps_floor"]) else "no",
            "surge (x daily demand)": (
                f"{int(float(r['surge_multiple']))}x" if _finite(r["surge_multiple"]) else "none"
            ),
            "destinations left out": int(float(r["shortfalls"])),
            "sorties": int(float(r["sorties"])),
            **_hours_cells(r, targets, r.get("hours")),
            "reach filmed at the horizon (%)": 100 * float(r["share"]),
        }
        rows.append(row)
    return pd.DataFrame(rows)


def _pairs(text: object, sep: str = ";") -> list[str]:
    """The items of a ``;``-separated text of a trade-off table ('' or NaN: none)."""
    if not isinstance(text, str):
        return []
    return [item.strip() for item in text.split(sep) if item.strip()]


def out_of_reach_text(unreachable: object, shortfalls: object) -> str:
    """``CMC (33.37 km short), HIMA (2.04 km short)`` from bases_k.csv's ``unreachable`` and
    ``shortfalls``; ``none`` when every destination is within reach."""
    km = {d: float(v) for d, v in (p.split(":") for p in _pairs(shortfalls))}
    names = _pairs(unreachable)
    if not names:
        return "none"
    return ", ".join(f"{d} ({km[d]:.2f} km short)" if d in km else d for d in names)


def bases_k_table(table: pd.DataFrame) -> pd.DataFrame:
    """One row per k of results/tradeoffs/bases_k.csv for display: k (``(chosen)`` after the k
    the bases stage chose), the bases (lat, lon), their delivery drones, the destinations out
    of reach (km short), the destinations the delivery schedule leaves out, the campaign's
    sorties, the hours from campaign.start to each target share of the road importance within
    reach of the k bases (text: 2 decimals, or ``not within <hours> h``), the share of it
    filmed at the horizon (%), the share of the island's road importance filmed (%) and the
    pools flown (``campaign``: the main campaign's; ``planned``: planned for this k)."""
    targets = target_columns(table)
    rows = []
    for _, r in table.sort_values("k", kind="stable").iterrows():
        rows.append(
            {
                "k": f"{int(r['k'])}" + (" (chosen)" if _flag(r["chosen"]) else ""),
                "bases (lat, lon)": ", ".join(_pairs(r["bases"])),
                "delivery drones": ", ".join(
                    f"base {b}: {d}"
                    for b, d in (p.split(":") for p in _pairs(r["delivery_drones"]))
                ),
                "out of reach": out_of_reach_text(r["unreachable"], r["shortfalls"]),
                "deliveries left out": int(float(r["delivery_shortfalls"])),
                "sorties": int(float(r["sorties"])),
                **_hours_cells(r, targets, r.get("hours")),
                "reach filmed at the horizon (%)": 100 * float(r["share"]),
                "island filmed at the horizon (%)": 100 * float(r["island_share"]),
                "pools": str(r["pools"]),
            }
        )
    return pd.DataFrame(rows)
