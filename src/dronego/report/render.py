"""Rendering of the report: the notebooks executed by papermill, merged and exported by nbconvert
into one self-contained HTML file."""

from __future__ import annotations

import glob
import logging
import os
import re
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from dronego.errors import ReportError
from dronego.files import atomic_path

log = logging.getLogger("dronego.report.render")

#: The report's two parts, in order (level-1 headings of the first cells of
#: notebooks/01_field_and_fleet.ipynb, before its own title): the
#: Answer (its sections :data:`ANSWER_SECTIONS`) first, then the paper's replication and the
#: rest of the report, whose first section is "The field".
PARTS: tuple[str, ...] = ("Answer", "Reproducing the paper")

#: The sections of the Answer part, in order.
ANSWER_SECTIONS: tuple[str, ...] = (
    "Bases and containers",
    "Deliveries",
    "First day's reconnaissance",
    "Time to film the roads",
    "Warnings",
    "Files to load",
)

#: The section headings of the report, in order (one level-2 markdown heading each in the
#: notebooks): the Answer's, then those of "Reproducing the paper".
SECTIONS: tuple[str, ...] = (
    *ANSWER_SECTIONS,
    "The field",
    "Drone ranges under load",
    "Cargo-bay packings",
    "Bases",
    "Containers and fleet",
    "Best routes",
    "Best pairs of routes",
    "Fleet route sets and island coverage",
    "Interactive map",
    "Regressions, lognormal fits and neighbour rules",
    "Experience learning: with vs without",
    "The paper's headline numbers and ours",
    "Data sources and licences",
    "Planner vs walk",
    "Campaign",
    "Flight plans",
    "Trade-offs",
)


#: nbconvert template: JupyterLab's, without the scripts it would fetch from CDNs (require.js,
#: MathJax, mermaid), so that the report is self-contained and opens offline.
TEMPLATE = """{%- extends 'index.html.j2' -%}
{%- block html_head_js_requirejs -%}{%- endblock html_head_js_requirejs -%}
{%- block html_head_js_mathjax -%}{%- endblock html_head_js_mathjax -%}
{%- block html_head_js_mermaidjs -%}{%- endblock html_head_js_mermaidjs -%}
{%- macro image(output, mime, kind) -%}
<div class="jp-RenderedImage jp-OutputArea-output">
<img src="data:{{ mime }};base64,{{ output.data[mime] | escape_html }}"
{%- set width = output | get_metadata('width', mime) -%}
{%- if width is not none %} width="{{ width | escape_html }}"{%- endif %}
 alt="{{ ((output | get_metadata('alt', mime)) or kind) | escape_html }}">
</div>
{%- endmacro -%}
{%- block data_png scoped -%}{{ image(output, 'image/png', 'figure') }}{%- endblock data_png -%}
{%- block data_jpg scoped -%}{{ image(output, 'image/jpeg', 'figure') }}{%- endblock data_jpg -%}
{%- block extra_css -%}
<style type="text/css">
body { max-width: 1500px; margin: 0 auto; }
.jp-RenderedHTMLCommon table { font-size: 12px; }
.jp-OutputArea-output { overflow-x: auto; }
.jp-OutputArea-output img { max-width: 100%; height: auto; }
</style>
{%- endblock extra_css -%}
"""

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def _interpreter_kernel_manager():
    """A jupyter_client KernelManager class whose kernel is ipykernel on this interpreter
    (``sys.executable``), whatever kernel specs are installed (user, system, JUPYTER_PATH)."""
    import zmq
    from ipykernel.kernelspec import RESOURCES, get_kernel_dict
    from jupyter_client import KernelManager
    from jupyter_client.kernelspec import KernelSpec
    from traitlets import default

    class InterpreterKernelManager(KernelManager):
        """Runs ``sys.executable -m ipykernel_launcher`` for any kernel name, its local sockets
        encrypted with CurveZMQ where pyzmq supports it."""

        @default("transport_encryption")
        def _encryption(self) -> str:
            return "auto" if zmq.has("curve") else "disabled"

        @property
        def kernel_spec(self) -> KernelSpec:
            if self._kernel_spec is None:
                self._kernel_spec = KernelSpec(resource_dir=RESOURCES, **get_kernel_dict())
            return self._kernel_spec

    return InterpreterKernelManager


def execute_notebook(
    notebook: str | os.PathLike[str],
    output: str | os.PathLike[str],
    parameters: Mapping[str, Any],
    kernel_name: str = "python3",
    cwd: str | os.PathLike[str] | None = None,
    timeout_s: float | None = None,
):
    """Execute ``notebook`` with papermill into ``output`` and return it.

    Only the ``parameters`` its cell tagged ``parameters`` declares are passed. The kernel is
    ipykernel on this interpreter, recorded as ``kernel_name``; ``cwd`` is its working directory.
    A failing cell raises :class:`ReportError` naming the notebook, the cell and the error.

    papermill saves the notebook after every cell, so it executes into a temporary folder
    (``tempfile``, removed when done) and only the finished notebook is written to ``output``
    (atomically): a run killed mid-way leaves nothing half-written beside ``output``.
    """
    import nbformat
    import papermill
    from papermill.exceptions import PapermillExecutionError

    name = Path(notebook).name
    declared = papermill.inspect_notebook(str(notebook))
    passed = {k: v for k, v in parameters.items() if k in declared}
    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="dronego-report-") as scratch:
            nb = papermill.execute_notebook(
                str(notebook),
                str(Path(scratch) / name),
                parameters=passed,
                kernel_name=kernel_name,
                cwd=None if cwd is None else str(cwd),
                progress_bar=False,
                execution_timeout=timeout_s,
                kernel_manager_class=_interpreter_kernel_manager(),
            )
        nb.metadata.papermill["output_path"] = str(output)
        with atomic_path(output) as tmp:
            nbformat.write(nb, str(tmp))
    except PapermillExecutionError as error:
        trace = _ANSI.sub("", "\n".join(error.traceback))
        raise ReportError(
            f"notebook {name} failed at In [{error.exec_count}]: {error.ename}: "
            f"{_ANSI.sub('', str(error.evalue))}\n{trace}"
        ) from error
    log.info("executed %s in %.1f s", name, time.perf_counter() - start)
    return nb


def merge_notebooks(notebooks: Sequence[Any], title: str, intro: str = ""):
    """One notebook of ``notebooks`` (executed NotebookNodes) in order, after a title cell
    (``title``, ``intro`` and a table of contents of the level-1 and level-2 headings); code
    cells without outputs (parameters, imports) are left out."""
    import nbformat

    cells = []
    contents = []
    for i, nb in enumerate(notebooks):
        for j, cell in enumerate(nb.cells):
            if cell.cell_type == "code" and not cell.get("outputs"):
                continue
            cell = nbformat.from_dict(dict(cell))
            cell["id"] = f"nb{i + 1}-cell{j + 1}"
            cells.append(cell)
            if cell.cell_type == "markdown":
                for line in cell.source.splitlines():
                    match = re.match(r"^(#{1,2})\s+(.+?)\s*$", line)
                    if match:
                        contents.append((len(match.group(1)), match.group(2)))
    toc = "\n".join(
        f"{'  ' * (level - 1)}- [{text}](#{text.replace(' ', '-')})" for level, text in contents
    )
    head = nbformat.v4.new_markdown_cell(
        f"# {title}\n\n{intro}\n\n**Contents**\n\n{toc}\n", id="report-title"
    )
    merged = nbformat.v4.new_notebook(cells=[head, *cells])
    if notebooks:
        merged.metadata = nbformat.from_dict(dict(notebooks[0].metadata))
        merged.metadata.pop("papermill", None)
    merged.metadata["title"] = title
    return merged


def export_html(nb) -> str:
    """One self-contained HTML page of ``nb`` (nbconvert, lab template without CDN scripts):
    code cells' input and prompts left out, images embedded as base64."""
    from jinja2 import DictLoader
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(
        template_name="lab",
        extra_loaders=[DictLoader({"dronego_report.html.j2": TEMPLATE})],
        template_file="dronego_report.html.j2",
        exclude_input=True,
        exclude_input_prompt=True,
        exclude_output_prompt=True,
        embed_images=True,
    )
    body, _ = exporter.from_notebook_node(nb)
    return body


def render_notebooks(
    notebooks: Sequence[str | os.PathLike[str]],
    parameters: Mapping[str, Any],
    html_path: str | os.PathLike[str],
    executed_dir: str | os.PathLike[str] | None = None,
    kernel_name: str = "python3",
    cwd: str | os.PathLike[str] | None = None,
    title: str = "DroneGo report",
    intro: str = "",
    timeout_s: float | None = None,
) -> Path:
    """Execute each notebook with papermill (:func:`execute_notebook`; the executed copies go
    to ``executed_dir``, default the folder of ``html_path``, under their own names), merge them
    and write one self-contained HTML report to ``html_path`` (atomically).

    A failing notebook raises :class:`ReportError` naming it; no report is left at
    ``html_path`` then (an older one is removed first). Temporaries an earlier run killed
    mid-way left beside the outputs (``.<name>.*<suffix>``) are removed first too.
    """
    html_path = Path(html_path)
    folder = Path(executed_dir) if executed_dir is not None else html_path.parent
    for nb in notebooks:
        if (folder / Path(nb).name).resolve() == Path(nb).resolve():
            raise ValueError(f"executing {nb} into {folder} would overwrite it")
    html_path.unlink(missing_ok=True)
    # what an earlier run killed mid-way may have left (atomic_path's temporaries)
    for target in [html_path, *(folder / Path(nb).name for nb in notebooks)]:
        for stale in target.parent.glob(f".{glob.escape(target.name)}.*{target.suffix}"):
            stale.unlink()
    executed = [
        execute_notebook(nb, folder / Path(nb).name, parameters, kernel_name, cwd, timeout_s)
        for nb in notebooks
    ]
    html = export_html(merge_notebooks(executed, title, intro))
    with atomic_path(html_path) as tmp:
        tmp.write_text(html, encoding="utf-8")
    log.info("wrote %s (%.1f MB)", html_path, html_path.stat().st_size / 1e6)
    return html_path


def notebook_parameters(
    fixed: Mapping[str, Any],
    inputs: Mapping[str, Any],
    experiments: Sequence[str],
    per_experiment: Sequence[str],
    skip: Sequence[str] = ("notebooks", "data"),
) -> dict[str, Any]:
    """The papermill parameters of the report notebooks: the ``fixed`` ones, then every named
    input of the rule (``inputs``: name -> path or paths) not in ``skip`` nor ``fixed``, those
    named in ``per_experiment`` as ``{experiment: path}`` (one path per experiment of
    ``experiments``, in order)."""
    missing = sorted(set(per_experiment) - set(inputs))
    if missing:
        raise ValueError(f"per-experiment report inputs {missing} are not inputs of the rule")
    parameters = dict(fixed)
    for name, value in inputs.items():
        if name in per_experiment:
            parameters[name] = dict(zip(experiments, value, strict=True))
        elif name not in parameters and name not in skip:
            parameters[name] = value
    return parameters
