"""Execute the report notebooks with papermill and render them into one self-contained HTML."""

import logging
import os
from datetime import UTC, datetime

import yaml

from dronego.config import resolved_config
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.report.render import notebook_parameters, render_notebooks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("render_report")
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    # The configuration of this run (config files and overrides merged, every experiment's
    # settings resolved), read by the notebooks.
    with atomic_path(output.config) as tmp:
        tmp.write_text(yaml.safe_dump(resolved_config(snakemake.config), sort_keys=False))
    experiments = list(params.experiments)
    fixed = {
        "root": os.getcwd(),
        "config_file": output.config,
        "run_name": params.run_name,
        "experiments": experiments,
        "provenance_json": [os.path.join(folder, "provenance.json") for folder in inputs.data],
        "manifest_csv": inputs.manifest_csv[0] if len(inputs.manifest_csv) else None,
    }
    # The per-source inputs of the campaign, as {source: path}.
    for name in params.per_source:
        fixed[name] = dict(zip(params.sources, inputs[name], strict=True))
    parameters = notebook_parameters(
        fixed, dict(inputs.items()), experiments, list(params.per_experiment)
    )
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
            f"Rendered {stamp} by the workflow's `render_report` rule from this run's "
            "`results/`. The executed notebooks are beside this file; `config.yaml` holds the "
            "configuration."
        ),
    )


main(snakemake)
