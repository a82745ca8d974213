"""The memo's text (markdown), composed from the run's result tables alone (docs/model.md
section 14): every number is read from a table, none is typed in. Pure: tables in, text out.

Sections: the header (To / From / Date / Subject) and the bottom line, then 1 the system
(containers in force and what they ship), 2 where the containers go, 3 the delivery plan, 4 when
the roads will be filmed, 5 the trade-offs in numbers and 6 the warnings."""

from __future__ import annotations

import datetime as dt
from collections.abc import Sequence

import pandas as pd

from dronego.campaign.summary import clock_column, target_column
from dronego.memo.tables import (
    MemoParams,
    MemoTables,
    base_ids,
    campaign_rows,
    changed_bases,
    check_tables,
    clock_text,
    counts,
    days_text,
    hours_text,
    local_zone,
    md_table,
    missing,
    mix_column,
    multiple_text,
    pairs,
    row_of,
    scope_row,
    share_text,
    target,
    target_label,
)


def fill_label(fill: str) -> str:
    """The container fill in force in words (config fleet.fill)."""
    if fill == "recommended":
        return "the recommended container mix"
    return "the paper's container fill (fewest drones, most medicine)"


def reached_by(tables: MemoTables, share: float, params: MemoParams) -> str:
    """``by Fri 22 Sep 12:03 (30.06 h after the start)`` for the reach of all bases, or
    ``not within 72 h``."""
    row = scope_row(tables, params, "all")
    hours = row.get(target_column(share))
    if missing(hours):
        return f"not within the {params.hours:g} h horizon"
    return f"by {clock_text(row.get(clock_column(share)))} ({hours_text(hours, params.hours)})"


def recommendation_sentence(tables: MemoTables, params: MemoParams) -> str:
    """What the recommendation changes, in one sentence (recommendation.csv)."""
    changed = changed_bases(tables)
    floor = f"{params.min_supporting_days:g}"
    if not changed:
        return (
            "The trade-off study (section 5) finds no better mix: the paper's fill is the "
            "recommendation at every base."
        )
    which = ", ".join(str(b) for b in changed)
    verb = "ship" if params.fill == "recommended" else "recommend shipping"
    return (
        f"We {verb} more reconnaissance drones and less medicine at base{'s' * (len(changed) > 1)}"
        f" {which}: they film {target_label(target(tables, params))} of the base's reach sooner"
        f" and still keep at least {floor} days of stock (section 5)."
    )


def bottom_line(tables: MemoTables, params: MemoParams) -> str:
    """The memo's first paragraph: what is shipped where, when the roads are filmed, the
    deliveries and the first stock-out, and what the recommendation changes."""
    n = len(tables.bases)
    t = target(tables, params)
    island = scope_row(tables, params, "island")
    everything = scope_row(tables, params, "all")
    a = tables.assignment
    served = int(a["status"].astype(str).str.startswith("reachable").sum())
    outs = tables.delivery_summary["stock_out_date"].dropna().astype(str)
    first_out = f"; the first container runs out of medicine on {min(outs)}" if len(outs) else ""
    island_text = f" ({share_text(island['share'])} of the island's)" if island is not None else ""
    when = reached_by(tables, t, params)
    filmed = (
        f"The drones film {target_label(t)} of the road importance within reach of the bases "
        f"{when} and {share_text(everything['share'])}{island_text} by the end of the "
        f"{params.hours:g} h horizon."
        if not when.startswith("not within")
        else f"The drones film {share_text(everything['share'])} of the road importance within "
        f"reach of the bases{island_text} by the end of the {params.hours:g} h horizon, short of "
        f"{target_label(t)}."
    )
    return (
        f"**Bottom line.** Ship {n} containers, one to each of {n} bases (section 2), packed with "
        f"{fill_label(params.fill)}; each holds at least "
        f"{days_text(tables.containers['supporting_days'].min())} days of medicine. {filmed} "
        f"The delivery drones serve {served} of "
        f"{len(a)} destinations every day{first_out}. {recommendation_sentence(tables, params)}"
    )


def header(params: MemoParams) -> str:
    """The memo's title and its To / From / Date / Subject lines (the date: the campaign's
    start, omitted when there is none)."""
    lines = [
        "# Memo",
        "",
        "**To:** the CEO, HELP, Inc.  ",
        f"**From:** the DroneGo design team (run {params.name})  ",
    ]
    if params.start:
        day = dt.datetime.fromisoformat(str(params.start)).date()
        lines.append(f"**Date:** {day.day} {day:%B %Y} (the first day of operations)  ")
    lines.append(
        "**Subject:** the drone disaster-response system: what to ship, where it goes, what it buys"
    )
    return "\n".join(lines)


def package_columns(containers: pd.DataFrame) -> list[str]:
    """The package types of results/containers/containers.csv (those with a ``_per_day``
    column), in its order."""
    return [c for c in containers.columns if f"{c}_per_day" in containers.columns]


def shipped_drones(container: pd.Series) -> str:
    """A containers.csv row's drones shipped by type, ``4 B, 2 H`` (spares included)."""
    drones = [
        (c.removeprefix("drone_"), container[c])
        for c in container.index
        if c.startswith("drone_") and not missing(container[c]) and float(container[c]) > 0
    ]
    return ", ".join(f"{float(n):.0f} {d}" for d, n in drones) or "none"


def shipped_packages(container: pd.Series, packages: Sequence[str]) -> str:
    """A containers.csv row's packages shipped, ``1755 MED1, 988 MED2`` (none: ``none``)."""
    items = [(p, float(container[p])) for p in packages if float(container[p]) > 0]
    return ", ".join(f"{n:.0f} {p}" for p, n in items) or "none"


def flying_in_force(tables: MemoTables, params: MemoParams, base: int) -> str:
    """The reconnaissance drones that fly the campaign at ``base`` with the fill in force
    (recommendation.csv: the paper's or the recommended)."""
    rec = tables.recommendation
    if not len(rec) or base not in set(rec["base"].astype(int)):
        return "-"
    row = row_of(rec, base)
    column = (
        "flying_reconnaissance" if params.fill == "recommended" else "paper_flying_reconnaissance"
    )
    return f"{float(row[column]):.0f}"


def roles_text(fleet: pd.DataFrame) -> str:
    """The drone types and their roles (results/fleet/fleet.csv), ``B: delivery+reconnaissance;
    H: tethered``."""
    roles = fleet.drop_duplicates(["drone", "role"]).sort_values("drone")
    return "; ".join(f"{r.drone}: {r.role}" for r in roles.itertuples()) or "none"


def other_fill_sentence(tables: MemoTables, params: MemoParams) -> str:
    """What the fill not in force would ship instead, per base where it differs
    (recommendation.csv, and container_mix.csv for the paper's drones shipped): with
    ``fill: paper`` the recommendation, with ``fill: recommended`` the paper's fill."""
    rec = tables.recommendation.sort_values("base")
    mix = tables.container_mix
    items = []
    for _, r in rec[rec["mix"].astype(int) != 0].iterrows():
        base = int(r["base"])
        if params.fill == "paper":
            shipped, flying, days = (
                r["shipped_drones"],
                r["flying_reconnaissance"],
                r["supporting_days"],
            )
        else:
            paper = mix[(mix["base"].astype(int) == base) & (mix["mix"].astype(int) == 0)]
            shipped = paper["shipped_drones"].iloc[0] if len(paper) else ""
            flying, days = r["paper_flying_reconnaissance"], r["paper_supporting_days"]
        items.append(
            f"base {base} {counts(shipped)} ({float(flying):.0f} flying, {days_text(days)} days "
            "of stock)"
        )
    if not items:
        return "The recommendation is the paper's fill at every base."
    other = "The recommendation" if params.fill == "paper" else "The paper's fill"
    return f"{other} would ship instead: " + "; ".join(items) + " (section 5)."


def system_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 1: per base the container in force (containers.csv): drones shipped by type,
    reconnaissance drones flying, packages by type, fill ratio and supporting days."""
    packages = package_columns(tables.containers)
    rows = []
    for base in base_ids(tables):
        c = row_of(tables.containers, base)
        rows.append(
            [
                base,
                shipped_drones(c),
                flying_in_force(tables, params, base),
                shipped_packages(c, packages),
                share_text(c["fill_ratio"]),
                days_text(c["supporting_days"]),
            ]
        )
    header = ["base", "drones shipped", "flying", "packages shipped", "fill", "days of stock"]
    return "\n".join(
        [
            "## 1. The recommended system",
            "",
            f"In force (setting `fleet.fill: {params.fill}`): {fill_label(params.fill)}, one "
            "container per base. Drones shipped include spares; *flying*: the reconnaissance "
            f"drones that film the roads. Roles: {roles_text(tables.fleet)}. *Fill*: packed "
            "share of the container's volume; *days of stock*: days the medicine lasts at the "
            f"daily demand. {other_fill_sentence(tables, params)}",
            "",
            md_table(header, rows),
        ]
    )


def status_word(row: pd.Series) -> str:
    """A destination's status in a word: ``reachable``, ``tight`` or ``out of reach``."""
    if not str(row["status"]).startswith("reachable"):
        return "out of reach"
    return "tight" if str(row["tight"]).lower() == "true" else "reachable"


def destination_row(
    lead: Sequence[object], row: pd.Series, margin_km: float, tight_km: float
) -> list[object]:
    """A row of section 2's table: the base's ``lead`` cells, then destination ``row``'s name,
    path as flown (km), ``margin_km`` (the smallest of its delivery sorties; NaN: none flown,
    ``-``) and status (:func:`status_word`; ``tight`` too when ``margin_km`` is under
    ``tight_km``, fleet.tight_margin_km)."""
    margin = "-" if missing(margin_km) else f"{float(margin_km):.2f}"
    status = status_word(row)
    if status == "reachable" and not missing(margin_km) and float(margin_km) < tight_km:
        status = "tight"
    return [*lead, row["destination"], f"{float(row['distance_km']):.2f}", margin, status]


def placement_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 2: per base its position (bases.csv), delivery drone and the destinations it
    serves (base_destinations.csv): path as flown (km), the smallest range margin of the
    delivery sorties flown to it (delivery schedule, km) and its status."""
    margins = tables.delivery_schedule.groupby(["base", "destination"])["margin_km"].min()
    rows = []
    for base in base_ids(tables):
        b = row_of(tables.bases, base)
        own = tables.assignment[tables.assignment["base"].astype(int) == base]
        lead = [base, f"{float(b['lat']):.4f}", f"{float(b['lon']):.4f}", b["delivery_drone"]]
        for i, (_, d) in enumerate(own.sort_values("destination").iterrows()):
            margin = margins.get((base, d["destination"]), float("nan"))
            cells = lead if i == 0 else [""] * 4
            rows.append(destination_row(cells, d, margin, float(params.tight_margin_km)))
        if own.empty:
            rows.append([*lead, "none", "", "", ""])
    header = ["base", "lat", "lon", "drone", "destination", "path km", "margin km", "status"]
    return "\n".join(
        [
            "## 2. Where the containers go",
            "",
            "One container at each base (latitude, longitude, WGS 84). Each base's delivery drone "
            "serves its destinations; *path km*: the flight path one way as flown; *margin km*: "
            "the range left on the tightest delivery sortie to it.",
            "",
            md_table(header, rows),
        ]
    )


def delivery_row(own: pd.DataFrame) -> list[object]:
    """Section 3's row of one base's delivery summary rows ``own`` (one per day): day 1's
    drone, drones, sorties, drone-hours and local flying span; the smallest surge multiple over
    the days; the supporting days and the stock-out date."""
    own = own.sort_values("day")
    first = own.iloc[0]
    drone = f"{first['delivery_drone']}" + (
        " (films too)" if str(first["shared"]) == "True" else ""
    )
    span = (
        f"{clock_text(first['first_takeoff_local'], False)}-"
        f"{clock_text(first['latest_landing_local'], False)}"
    )
    outs = own["stock_out_date"].dropna().astype(str)
    return [
        int(first["base"]),
        drone,
        f"{float(first['drones']):.0f}",
        f"{float(first['sorties']):.0f}",
        f"{float(first['drone_hours']):.2f}",
        span,
        multiple_text(own["surge_multiple"].min()),
        days_text(first["supporting_days"]),
        min(outs) if len(outs) else "not within the data",
    ]


def delivery_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 3: the delivery plan per base (results/delivery/summary.csv; day 1 and the
    smallest surge multiple over the days) and its sorties in all (the schedule)."""
    summary = tables.delivery_summary
    rows = [delivery_row(own) for _, own in summary.groupby("base", sort=True)]
    days = summary["day"].nunique()
    header = ["base", "drone", "drones", "sorties/day", "drone-h/day", "day 1 flying"]
    header += ["surge", "days of stock", "stock runs out"]
    return "\n".join(
        [
            "## 3. The delivery plan",
            "",
            f"Every day of the {days}-day horizon each destination in range receives its daily "
            f"demand: {len(tables.delivery_schedule)} delivery sorties in all. *Day 1 flying*: "
            f"first take-off to last landing ({local_zone(params, tables)}). *Surge*: the "
            "largest whole multiple of the daily demand the base's delivery drones fly within "
            "one day's flying windows (the smallest over the days); *stock runs out*: the date "
            "the container's medicine is used up at the daily demand.",
            "",
            md_table(header, rows),
        ]
    )


def scope_name(scope: str) -> str:
    """A campaign summary scope in words: ``all`` as ``all bases``."""
    return "all bases" if scope == "all" else str(scope)


def filming_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 4: when the roads will be filmed (results/campaign/summary.csv, rows of
    ``params.source``): the local times and hours to each target over the reach of all bases,
    a table per scope (hours to each target, share at the horizon, sorties), and the island's
    share at the horizon."""
    rows_ = campaign_rows(tables, params)
    scopes = rows_[rows_["scope"] != "island"]
    rows = [
        [scope_name(r["scope"])]
        + [hours_text(r.get(target_column(t)), params.hours, False) for t in params.targets]
        + [share_text(r["share"]), f"{float(r['sorties']):.0f}", f"{float(r['flown_km']):.0f}"]
        for _, r in scopes.iterrows()
    ]
    header = ["reach of", *(f"h to {target_label(t)}" for t in params.targets)]
    header += [f"filmed at {params.hours:g} h", "sorties", "km flown"]
    when = "; ".join(f"{target_label(t)} {reached_by(tables, t, params)}" for t in params.targets)
    island = scope_row(tables, params, "island")
    island_text = (
        f" Over the whole island the drones film {share_text(island['share'])} of the road "
        f"importance by the horizon (the rest is out of the drones' reach)."
        if island is not None
        else ""
    )
    return "\n".join(
        [
            "## 4. When the roads will be filmed",
            "",
            f"Share of the road importance within reach of the bases filmed, from the start "
            f"({local_zone(params, tables)}): {when}.{island_text}",
            "",
            md_table(header, rows),
        ]
    )


def mix_rows(tables: MemoTables, params: MemoParams, base: int) -> list[list[object]]:
    """Section 5's rows of ``base``: the paper's fill and the recommendation (from
    recommendation.csv: flying reconnaissance drones, supporting days, surge multiple, hours to
    the target) and the largest mix of container_mix.csv (the most extra drones), each with its
    drones shipped (container_mix.csv) and whether it keeps the stock floor; one row per mix,
    its labels joined when two are the same mix."""
    t = target(tables, params)
    rec = row_of(tables.recommendation, base)
    mixes = tables.container_mix[tables.container_mix["base"].astype(int) == base]
    largest = mixes.sort_values(["extra_drones", "mix"]).iloc[-1]
    entries = {
        int(rec["mix"]): ["recommended", rec["flying_reconnaissance"], rec["supporting_days"],
                          rec["surge_multiple"], rec["hours_to_target"]],
    }  # fmt: skip
    if 0 in entries:
        entries[0][0] = "paper, recommended"
    else:
        entries[0] = ["paper", rec["paper_flying_reconnaissance"], rec["paper_supporting_days"],
                      rec["paper_surge_multiple"], rec["paper_hours_to_target"]]  # fmt: skip
    if int(largest["mix"]) not in entries:
        entries[int(largest["mix"])] = [
            "largest",
            largest["flying_reconnaissance"],
            largest["supporting_days"],
            largest["surge_multiple"],
            largest.get(mix_column(t)),
        ]
    else:
        entries[int(largest["mix"])][0] += ", largest"
    return [mix_row(base, mix, entry, mixes, params) for mix, entry in sorted(entries.items())]


def mix_row(
    base: int, mix: int, entry: Sequence[object], mixes: pd.DataFrame, params: MemoParams
) -> list[object]:
    """A row of section 5's mix table: ``base``, the ``mix`` labelled, and of ``entry``
    (label, flying reconnaissance drones, supporting days, surge multiple, hours to the target)
    the drones, the drones shipped (``mixes``, the base's rows of container_mix.csv), the days
    of stock and whether they keep the floor, the surge and the hours."""
    label, flying, days, surge, hours = entry
    shipped = mixes.loc[mixes["mix"].astype(int) == mix, "shipped_drones"]
    keeps = not missing(days) and float(days) >= float(params.min_supporting_days)
    return [
        base,
        f"{label} (mix {mix})",
        f"{float(flying):.0f}",
        counts(shipped.iloc[0]) if len(shipped) else "-",
        days_text(days),
        "yes" if keeps else "no",
        multiple_text(surge),
        hours_text(hours, params.hours, False),
    ]


def k_rows(tables: MemoTables, params: MemoParams) -> list[list[object]]:
    """Section 5's rows of the k comparison (bases_k.csv): k (the chosen one marked), the
    destinations out of reach, the hours to each target within reach of the k bases, the share
    within reach and of the island filmed at the horizon."""
    rows = []
    for _, r in tables.bases_k.sort_values("k").iterrows():
        out = str(r["unreachable"]).replace(";", ", ") if not missing(r["unreachable"]) else ""
        rows.append(
            [f"{int(r['k'])}" + (" (chosen)" if str(r["chosen"]) == "True" else "")]
            + [f"{int(r['n_unreachable'])}" + (f" ({out})" if out else "")]
            + [hours_text(r.get(mix_column(t)), params.hours, False) for t in params.targets]
            + [share_text(r["share"]), share_text(r["island_share"])]
        )
    return rows


def tradeoff_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 5: the trade-offs in numbers: per base the paper's fill, the recommendation and
    the largest mix (:func:`mix_rows`), why the recommendation, and the k comparison."""
    t = target(tables, params)
    rows = [row for base in changed_or_all(tables) for row in mix_rows(tables, params, base)]
    header = ["base", "mix", "flying", "drones shipped", "days of stock"]
    header += [f"{params.min_supporting_days:g}-day floor", "surge", f"h to {target_label(t)}"]
    reasons = [
        f"- Base {int(r['base'])}: {r['reason']}."
        for _, r in tables.recommendation.sort_values("base").iterrows()
        if not missing(r["reason"])
    ]
    k_header = ["bases (k)", "unreached", *(f"h to {target_label(s)}" for s in params.targets)]
    k_header += ["filmed in reach", "island filmed"]
    counts_text = ", ".join(
        f"{n} at base {int(b)}" for b, n in tables.container_mix.groupby("base").size().items()
    )
    return "\n".join(
        [
            "## 5. The trade-offs in numbers",
            "",
            "Each reconnaissance drone added to a container displaces medicine: more drones film "
            f"the roads sooner, the stock lasts fewer days. Mixes compared: {counts_text}. Hours "
            f"to {target_label(t)} of the base's own reach; *flying*: reconnaissance drones "
            f"flying; the recommendation films {target_label(t)} soonest among the mixes that "
            f"keep {params.min_supporting_days:g} days of stock and reach every destination.",
            "",
            md_table(header, rows),
            "",
            *reasons,
            "",
            f"Fewer or more bases (hours within reach of the k bases; shares at "
            f"{params.hours:g} h):",
            "",
            md_table(k_header, k_rows(tables, params)),
        ]
    )


def changed_or_all(tables: MemoTables) -> list[int]:
    """The bases of section 5's mix table: those of recommendation.csv, ascending."""
    return sorted(int(b) for b in tables.recommendation["base"])


def tight_warning(tables: MemoTables, params: MemoParams) -> str:
    """The destinations with a tight range margin: base_destinations.csv ``tight``, or a
    delivery sortie flown with less than ``params.tight_margin_km`` to spare (schedule)."""
    a = tables.assignment
    margins = tables.delivery_schedule.groupby(["base", "destination"])["margin_km"].min()
    flagged = {
        (int(r["base"]), r["destination"]) for _, r in a.iterrows() if status_word(r) == "tight"
    }
    flagged |= {(int(b), d) for (b, d), m in margins.items() if m < float(params.tight_margin_km)}
    items = [
        f"{d} (base {b}"
        + (f", {margins[(b, d)]:.2f} km to spare)" if (b, d) in margins.index else ")")
        for b, d in sorted(flagged)
    ]
    return (
        f"**Tight range margins** (under {float(params.tight_margin_km):g} km): "
        + (", ".join(items) if items else "none")
        + "."
    )


def reach_warnings(tables: MemoTables) -> list[str]:
    """The destinations no delivery drone of their base reaches (base_destinations.csv
    ``status``) and those the delivery schedule leaves out (delivery summary ``shortfalls``)."""
    a = tables.assignment
    out = a[~a["status"].astype(str).str.startswith("reachable")].sort_values(
        ["base", "destination"]
    )
    unreached = [
        f"{r['destination']} (base {int(r['base'])}: {r['status']})" for _, r in out.iterrows()
    ]
    short = {
        (int(r["base"]), d): km
        for _, r in tables.delivery_summary.iterrows()
        for d, km in pairs(r["shortfalls"])
    }
    shortfalls = [f"{d} from base {b} ({km:.2f} km short)" for (b, d), km in sorted(short.items())]
    return [
        "**Destinations out of reach:** " + ("; ".join(unreached) or "none") + ".",
        "**Deliveries left out** (no load split within range as flown): "
        + (", ".join(shortfalls) or "none")
        + ".",
    ]


def other_warnings(tables: MemoTables, params: MemoParams) -> list[str]:
    """The no-fly zones in force (always), containers whose stock runs out within the
    horizon and campaign targets not reached within it (only when they apply)."""
    zones = tables.no_fly
    names = f" ({', '.join(zones)})" if 0 < len(zones) <= 6 else ""
    out = [
        "**No-fly zones in force:** "
        + (f"{len(zones)} polygon{'s' * (len(zones) != 1)}{names}" if zones else "none")
        + "."
    ]
    s = tables.delivery_summary
    last = str(s["date"].max()) if len(s) else ""
    dated = s.dropna(subset=["stock_out_date"])
    early = dated[dated["stock_out_date"].astype(str) <= last].drop_duplicates("base")
    if len(early):
        out.append(
            "**Stock runs out within the horizon:** "
            + ", ".join(
                f"base {int(r['base'])} on {r['stock_out_date']}" for _, r in early.iterrows()
            )
            + "."
        )
    row = scope_row(tables, params, "all")
    late = [target_label(t) for t in params.targets if missing(row.get(target_column(t)))]
    if late:
        out.append(
            f"**Not filmed within the {params.hours:g} h horizon:** "
            + ", ".join(late)
            + " of the road importance within reach."
        )
    return out


def warnings_section(tables: MemoTables, params: MemoParams) -> str:
    """Section 6: the warnings, one bullet each (:func:`tight_warning`, :func:`reach_warnings`,
    :func:`other_warnings`)."""
    found = [
        tight_warning(tables, params),
        *reach_warnings(tables),
        *other_warnings(tables, params),
    ]
    return "\n".join(["## 6. Warnings", "", *(f"- {w}" for w in found)])


def compose_memo(tables: MemoTables, params: MemoParams) -> str:
    """The memo to HELP, Inc.'s CEO as markdown, from the run's result ``tables`` and its
    ``params`` (docs/model.md section 14): the header, the bottom line and sections 1-6."""
    check_tables(tables)
    parts = [
        header(params),
        bottom_line(tables, params),
        system_section(tables, params),
        placement_section(tables, params),
        delivery_section(tables, params),
        filming_section(tables, params),
        tradeoff_section(tables, params),
        warnings_section(tables, params),
    ]
    return "\n\n".join(parts) + "\n"
