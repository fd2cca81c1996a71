"""The package's shape: one folder per physics step, no import cycles, one adapter to ``wake``,
and a repository that points nowhere outside itself (issue 10)."""

import ast
import subprocess
import sys
from pathlib import Path

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())
PACKAGE = ROOT / "aeroelastic"
STEPS = ["structure", "aero", "response", "loads", "trim", "control", "results", "app"]


def _module_name(path):
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _top_level_imports(path):
    """Modules imported at module level (not inside functions: those load lazily)."""
    names = set()
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def _all_imports(path):
    """Every module imported anywhere in the file (lazy imports included)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


MODULES = {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def test_the_physics_steps_are_folders():
    for step in STEPS:
        assert (PACKAGE / step / "__init__.py").is_file(), step
    flat = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert flat == ["__init__.py", "errors.py", "executor.py", "flight.py", "version.py"]


def test_no_import_cycles():
    graph = {
        name: {m for m in _top_level_imports(path) if m in MODULES and m != name}
        for name, path in MODULES.items()
    }
    state = {}

    def visit(name, stack):
        state[name] = "open"
        for child in graph[name]:
            if state.get(child) == "open":
                raise AssertionError(" -> ".join([*stack, name, child]))
            if child not in state:
                visit(child, [*stack, name])
        state[name] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [])


def test_exactly_one_module_imports_wake():
    importers = sorted(
        name
        for name, path in MODULES.items()
        if any(m == "wake" or m.startswith("wake.") for m in _all_imports(path))
    )
    assert importers == ["aeroelastic.aero.free_wake"]


def test_the_trim_core_imports_without_wake_or_taichi():
    code = (
        "import sys, aeroelastic, aeroelastic.trim.solve, aeroelastic.control.optimize;"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('wake', 'taichi')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_nothing_points_outside_the_repository():
    outside = ("findings.md", "ARCHITECTURE", "../shared", "shared/design", "shared/reference")
    suffixes = {".py", ".md", ".toml", ".ipynb", ".cfg"}
    tracked = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    files = [
        ROOT / name
        for name in tracked
        if Path(name).suffix in suffixes and Path(name).name != Path(__file__).name
    ]
    hits = [
        f"{p.relative_to(ROOT)}: {word}"
        for p in files
        for word in outside
        if word in p.read_text(encoding="utf-8", errors="replace")
    ]
    assert not hits, hits
