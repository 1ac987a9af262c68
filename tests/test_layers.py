"""The layering the README promises, held: core <- recorder <- replay <- the CLI shell.

Every import counts, including those inside functions (a lazy import is still a dependency).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("movplan", "recorder", "replay")


def layer(module: str) -> int:
    """0 the planner core, 1 the recorder, 2 replay, 3 the command-line shell."""
    if module in ("movplan.cli", "movplan.__main__") or module.startswith("movplan.cli."):
        return 3
    top = module.split(".")[0]
    return {"movplan": 0, "recorder": 1, "replay": 2}[top]


def module_name(root: Path, path: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(root: Path, path: Path) -> set[str]:
    """The first-party modules ``path`` imports, relative imports resolved."""
    name = module_name(root, path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            found.add(mod)
            # ``from . import x`` imports the submodule x
            found.update(f"{mod}.{a.name}" for a in node.names)
    known = {module_name(root, p) for pkg in PACKAGES for p in (root / pkg).rglob("*.py")}
    return {m for m in found if m in known}


def upward_imports(root: Path) -> list[str]:
    """Every import of a module from a higher layer than the importer's."""
    bad = []
    for pkg in PACKAGES:
        for path in sorted((root / pkg).rglob("*.py")):
            me = module_name(root, path)
            for other in sorted(imports_of(root, path)):
                if layer(other) > layer(me):
                    bad.append(f"{me} imports {other}")
    return bad


def import_cycles(root: Path) -> list[list[str]]:
    """Cycles among first-party modules (a package importing its own submodules excluded)."""
    graph: dict[str, set[str]] = {}
    for pkg in PACKAGES:
        for path in (root / pkg).rglob("*.py"):
            me = module_name(root, path)
            graph[me] = {o for o in imports_of(root, path) if not o.startswith(me + ".")}
    cycles: list[list[str]] = []
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(n: str) -> None:
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            # a package's __init__ re-exporting is not a dependency of its submodules on it
            if n.startswith(m + "."):
                continue
            if state.get(m) == 1:
                cycles.append(stack[stack.index(m) :] + [m])
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n)
    return cycles


def test_no_package_imports_a_higher_layer() -> None:
    assert upward_imports(ROOT) == []


def test_no_module_import_cycles() -> None:
    assert import_cycles(ROOT) == []


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    for pkg in PACKAGES:
        (tmp_path / pkg).mkdir(exist_ok=True)
        (tmp_path / pkg / "__init__.py").touch()
    return tmp_path


def test_an_upward_import_is_caught_even_inside_a_function(tmp_path: Path) -> None:
    root = _tree(
        tmp_path,
        {
            "movplan/core.py": "def f():\n    from replay.reader import read_log\n",
            "replay/reader.py": "from movplan import core\nfrom recorder.sink import S\n",
            "recorder/sink.py": "from .. import movplan\nS = 1\n",
            "movplan/cli/__init__.py": "import replay.reader\n",
        },
    )
    assert upward_imports(root) == ["movplan.core imports replay.reader"]


def test_a_cycle_is_caught(tmp_path: Path) -> None:
    root = _tree(
        tmp_path,
        {"movplan/a.py": "from .b import x\ny = 1\n", "movplan/b.py": "from .a import y\nx = 1\n"},
    )
    assert import_cycles(root) == [["movplan.a", "movplan.b", "movplan.a"]]
