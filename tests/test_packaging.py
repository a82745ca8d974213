"""pyproject.toml declares what the library imports: every third-party module imported by
src/dronego (and by the workflow's scripts) belongs to a distribution listed in
``[project] dependencies`` (the scripts may also use the ``workflow`` extra), and each of
those is pinned in environment.lock, which `make` installs."""

from __future__ import annotations

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions

import pytest

from helpers import ROOT


def canonical(name: str) -> str:
    """A distribution name as PEP 503 compares them."""
    return re.sub(r"[-_.]+", "-", name).lower()


def requirement_names(lines) -> set[str]:
    """The distribution names of requirement strings (specifiers, extras, markers dropped)."""
    names = set()
    for line in lines:
        line = line.split("#", 1)[0].strip()
        if line:
            names.add(canonical(re.split(r"[\s<>=!~;\[]", line, maxsplit=1)[0]))
    return names


def imported_modules(folder) -> dict[str, str]:
    """{top-level module: first file importing it} of every absolute import under ``folder``,
    at any depth of the code (lazy imports in functions included)."""
    found: dict[str, str] = {}
    for path in sorted(folder.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                found.setdefault(name.split(".")[0], str(path.relative_to(ROOT)))
    return found


def third_party(found: dict[str, str]) -> dict[str, str]:
    return {
        module: where
        for module, where in found.items()
        if module not in sys.stdlib_module_names and module not in ("dronego", "__future__")
    }


@pytest.fixture(scope="module")
def project():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def distributions_of(modules: dict[str, str]) -> dict[str, str]:
    """{distribution: file importing it}; a module no installed distribution provides fails."""
    provided = packages_distributions()
    out = {}
    for module, where in modules.items():
        assert module in provided, (
            f"{where} imports {module!r}, which no installed package provides"
        )
        for dist in provided[module]:
            out[canonical(dist)] = where
    return out


def test_every_library_import_is_a_declared_dependency(project):
    declared = requirement_names(project["dependencies"])
    used = distributions_of(third_party(imported_modules(ROOT / "src" / "dronego")))
    missing = {dist: where for dist, where in used.items() if dist not in declared}
    assert not missing, f"imported by src/ but not in pyproject.toml dependencies: {missing}"


def test_every_script_import_is_declared(project):
    declared = requirement_names(project["dependencies"])
    declared |= requirement_names(project["optional-dependencies"]["workflow"])
    used = distributions_of(third_party(imported_modules(ROOT / "workflow" / "scripts")))
    missing = {dist: where for dist, where in used.items() if dist not in declared}
    assert not missing, f"imported by workflow/scripts but not declared: {missing}"


def test_every_dependency_is_pinned_in_the_lock(project):
    wanted = requirement_names(project["dependencies"])
    for extra in project["optional-dependencies"].values():
        wanted |= requirement_names(extra)
    lines = (ROOT / "environment.lock").read_text().splitlines()
    pinned = {canonical(line.split("==")[0]) for line in lines if "==" in line and line[0] != " "}
    assert wanted <= pinned, f"not pinned in environment.lock: {sorted(wanted - pinned)}"


def test_the_import_scan_sees_lazy_imports(tmp_path):
    """The scan must find an import inside a function (the library imports timezonefinder
    there), or a missing dependency would hide behind it."""
    module = ROOT / "src" / "dronego" / "campaign" / "daylight.py"
    found = imported_modules(module.parent)
    assert found.get("timezonefinder") == str(module.relative_to(ROOT))
