"""docs/architecture.md follows the code: its table lists every rule of the Snakefile and of
workflow/rules/*.smk with its rule file and script, every script exists and is run by a rule,
and the library modules named for a script are those it imports."""

from __future__ import annotations

import re
from pathlib import Path

from helpers import ROOT

DOC = ROOT / "docs" / "architecture.md"
SCRIPTS = ROOT / "workflow" / "scripts"
RULE = re.compile(r"^(?:rule|checkpoint)\s+(\w+):", re.MULTILINE)
SCRIPT = re.compile(r"^\s+script:\s*\n\s+\"\.\./scripts/([\w.]+)\"", re.MULTILINE)
IMPORT = re.compile(r"^\s*from dronego\.([\w.]+) import", re.MULTILINE)
#: Modules of every script, left out of the table: logging setup and atomic writes.
PLUMBING = {"logs", "files"}
NONE = "-"


def rule_files() -> list[Path]:
    return [ROOT / "Snakefile", *sorted((ROOT / "workflow" / "rules").glob("*.smk"))]


def rules_in_code() -> dict[tuple[str, str], str]:
    """(rule file name, rule) -> the script it runs (NONE for none), read from the rule
    files: a rule's block runs from its ``rule``/``checkpoint`` line to the next one."""
    found = {}
    for path in rule_files():
        text = path.read_text()
        starts = list(RULE.finditer(text))
        for i, match in enumerate(starts):
            end = starts[i + 1].start() if i + 1 < len(starts) else len(text)
            script = SCRIPT.search(text, match.end(), end)
            found[(path.name, match.group(1))] = script.group(1) if script else NONE
    return found


def table_rows() -> list[list[str]]:
    """The rows of the doc's table of rules: cells without their backticks."""
    rows = []
    for line in DOC.read_text().splitlines():
        cells = [c.strip().strip("`") for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and len(cells) == 4 and cells[0].endswith((".smk", "Snakefile")):
            rows.append(cells)
    return rows


def imported_modules(script: str) -> set[str]:
    return set(IMPORT.findall((SCRIPTS / script).read_text())) - PLUMBING


def listed(cell: str) -> set[str]:
    return {m.strip().strip("`") for m in cell.split(",") if m.strip().strip("`") != NONE}


def test_every_rule_is_in_the_table_with_its_rule_file_and_script():
    code = rules_in_code()
    table = {(f, rule): script for f, rule, script, _ in table_rows()}
    assert len(table) == len(table_rows()), "a rule is listed twice"
    missing = {k: v for k, v in code.items() if table.get(k) != v}
    assert not missing, f"docs/architecture.md lacks or misstates (rule file, rule): {missing}"
    extra = sorted(set(table) - set(code))
    assert not extra, f"docs/architecture.md lists rules that are not in the code: {extra}"


def test_every_script_exists_and_is_run_by_a_rule():
    named = {script for *_, script, _ in table_rows() if script != NONE}
    assert all((SCRIPTS / s).is_file() for s in named), named - {
        p.name for p in SCRIPTS.glob("*.py")
    }
    assert {p.name for p in SCRIPTS.glob("*.py")} == named


def test_the_library_modules_of_each_script_are_those_it_imports():
    for rule_file, rule, script, modules in table_rows():
        names = listed(modules)
        for name in names:
            path = ROOT / "src" / "dronego" / name.replace(".", "/")
            assert path.with_suffix(".py").is_file() or (path / "__init__.py").is_file(), name
        if script != NONE:
            imported = imported_modules(script)
            assert names == imported, (
                f"docs/architecture.md, rule {rule} ({rule_file}): the script imports "
                + ", ".join(f"`{m}`" for m in sorted(imported))
            )


LIBRARY = ROOT / "src" / "dronego"
PACKAGE_IMPORT = re.compile(r"^\s*(?:from|import) dronego\.(\w+)", re.MULTILINE)


def package_imports() -> dict[str, set[str]]:
    """Each top-level package or module of the library -> the others it imports."""
    graph: dict[str, set[str]] = {}
    for path in LIBRARY.rglob("*.py"):
        package = path.relative_to(LIBRARY).parts[0].removesuffix(".py")
        imported = set(PACKAGE_IMPORT.findall(path.read_text())) - {package}
        graph.setdefault(package, set()).update(imported)
    return graph


def test_the_library_packages_import_one_another_without_a_cycle():
    graph = package_imports()
    for start in graph:
        stack, seen = [(start, [start])], set()
        while stack:
            package, path = stack.pop()
            for imported in graph.get(package, ()):
                assert imported != start, "import cycle: " + " -> ".join([*path, start])
                if imported not in seen:
                    seen.add(imported)
                    stack.append((imported, [*path, imported]))


def test_planner_and_campaign_use_the_route_layer_not_the_walk_or_analysis():
    graph = package_imports()
    for package in ("planner", "campaign", "routes"):
        assert not graph[package] & {"walk", "analysis"}, (package, sorted(graph[package]))
    assert not graph["routes"] & {"planner", "campaign", "fleet"}, sorted(graph["routes"])


#: The longest a library module may be (lines): a longer one is split by what its parts do.
MAX_MODULE_LINES = 600


def test_no_library_module_is_over_600_lines():
    lines = {
        str(path.relative_to(LIBRARY)): len(path.read_text().splitlines())
        for path in LIBRARY.rglob("*.py")
    }
    long = {module: n for module, n in lines.items() if n > MAX_MODULE_LINES}
    assert not long, f"library modules over {MAX_MODULE_LINES} lines: {long}"
