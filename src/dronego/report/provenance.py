"""The data-sources tables of the report: provenance records and the mirror's manifest."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

#: What the data-sources table shows for a field a provenance record lacks.
NOT_RECORDED = "(not recorded)"

#: The attribution OpenStreetMap data requires wherever it is shown.
OSM_ATTRIBUTION = "© OpenStreetMap contributors, ODbL"


def provenance_table(paths: Sequence[str | os.PathLike[str]]) -> pd.DataFrame:
    """One row per dataset of the retrieve rules' ``provenance.json`` files: role, mode,
    dataset, source, licence, number of files, size (MB), when it was retrieved, and the
    sha256 of a row that holds one file (empty for several).

    Mirror records carry dataset, source and licence per file; download records only at the
    top (if at all): missing values are taken from the record, else shown as "(not recorded)".
    """
    rows = []
    for path in paths:
        record = json.loads(Path(path).read_text())
        files = pd.DataFrame(record.get("files", []) or [{}])
        for column in ("dataset", "source", "licence"):
            fallback = record.get(column) or NOT_RECORDED
            files[column] = files[column].fillna(fallback) if column in files else fallback
        for keys, group in files.groupby(
            ["dataset", "source", "licence"], dropna=False, sort=False
        ):
            dataset, source, licence = keys
            rows.append(
                {
                    "role": record.get("role", ""),
                    "mode": record.get("mode", ""),
                    "dataset": dataset,
                    "source": source,
                    "licence": licence,
                    "files": int(group["path"].notna().sum()) if "path" in group else 0,
                    "MB": group["bytes"].sum() / 1e6 if "bytes" in group else np.nan,
                    "retrieved_at": record.get("retrieved_at", ""),
                    "sha256": (
                        str(group["sha256"].iloc[0])
                        if len(group) == 1 and "sha256" in group and group["sha256"].notna().all()
                        else ""
                    ),
                }
            )
    return pd.DataFrame(
        rows,
        columns=[
            "role",
            "mode",
            "dataset",
            "source",
            "licence",
            "files",
            "MB",
            "retrieved_at",
            "sha256",
        ],
    )


def manifest_table(path: str | os.PathLike[str]) -> pd.DataFrame:
    """The mirror's MANIFEST.csv summarised: files per (dataset, source, licence)."""
    manifest = pd.read_csv(path)
    return (
        manifest.groupby(["dataset", "source", "licence"], sort=False)
        .agg(roles=("role", lambda r: ", ".join(sorted(set(r)))), files=("path", "count"))
        .reset_index()
    )
