"""Execute the report notebooks with papermill and render them into one self-contained HTML."""

import logging
import os
from datetime import UTC, datetime

import yaml

from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.report import render_notebooks

setup_logging(snakemake.log[0])
log = logging.getLogger("render_report")
inputs, output, params = snakemake.input, snakemake.output, snakemake.params
experiments = list(params.experiments)
# The configuration of this run (config files and overrides merged), read by the notebooks.
with atomic_path(output.config) as tmp:
    tmp.write_text(yaml.safe_dump(dict(snakemake.config), sort_keys=False))

PER_EXPERIMENT = {
    "routes_png",
    "walk_summary_csv",
    "pairs_csv",
    "fleet_routes_csv",
    "island_csv",
    "chosen_routes_geojson",
}
parameters = {
    "root": os.getcwd(),
    "config_file": output.config,
    "run_name": params.run_name,
    "experiments": experiments,
    "provenance_json": [os.path.join(folder, "provenance.json") for folder in inputs.data],
    "manifest_csv": inputs.manifest_csv[0] if len(inputs.manifest_csv) else None,
}
for name, value in inputs.items():
    if name in PER_EXPERIMENT:
        parameters[name] = dict(zip(experiments, value, strict=True))
    elif name not in parameters and name not in ("notebooks", "data"):
        parameters[name] = value
log.info(
    "notebooks %s, working directory %s",
    [os.path.basename(n) for n in inputs.notebooks],
    os.getcwd(),
)
stamp = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
render_notebooks(
    list(inputs.notebooks),
    parameters,
    output.html,
    executed_dir=os.path.dirname(output.html),
    kernel_name=params.kernel_name,
    cwd=os.getcwd(),
    title=f"DroneGo report: {params.run_name}",
    intro=(
        f"Rendered {stamp} by the workflow's `render_report` rule from this run's `results/`. "
        "The executed notebooks are beside this file; `config.yaml` holds the configuration."
    ),
)
