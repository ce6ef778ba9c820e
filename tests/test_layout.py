"""The package's layout keeps its rules: every module says what it owns, no import loops between
modules, no module reaching into another's private names, no function over about 80 lines
without a reason said in its docstring ("... long because ...")."""

from __future__ import annotations

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "fivepoint_sports"
MAX_LINES = 80


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in PACKAGE.rglob("*.py")}
TREES = {name: ast.parse(path.read_text()) for name, path in MODULES.items()}


def absolute(module: str, node: ast.ImportFrom) -> str:
    """The absolute module an ImportFrom in ``module`` names."""
    if not node.level:
        return node.module or ""
    is_package = MODULES[module].name == "__init__.py"
    base = module.split(".")[: len(module.split(".")) - node.level + (1 if is_package else 0)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_at_import_time(module: str) -> set[str]:
    """The package modules ``module`` imports when it is imported (not those imported inside
    functions or only for type checking), with the packages they sit in."""
    out = set()
    for node in TREES[module].body:
        if not isinstance(node, ast.ImportFrom):
            continue
        target = absolute(module, node)
        if not target.startswith("fivepoint_sports"):
            continue
        for alias in node.names:
            sub = f"{target}.{alias.name}"
            out.add(sub if sub in MODULES else target)
    for name in list(out):  # importing a module imports its packages first
        parts = name.split(".")
        out.update(".".join(parts[:i]) for i in range(1, len(parts)))
    out.discard(module)
    return {m for m in out if m in MODULES and not module.startswith(m + ".")}


def test_every_module_says_what_it_owns() -> None:
    missing = [name for name, tree in TREES.items() if not ast.get_docstring(tree)]
    assert not missing


def test_no_import_loops() -> None:
    graph = {name: imports_at_import_time(name) for name in MODULES}
    state: dict[str, int] = {}  # 1: on the path, 2: done

    def visit(name: str, path: list[str]) -> None:
        state[name] = 1
        for dep in sorted(graph[name]):
            if state.get(dep) == 1:
                raise AssertionError("import loop: " + " -> ".join(path + [name, dep]))
            if dep not in state:
                visit(dep, path + [name])
        state[name] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [])


def test_no_module_imports_another_modules_private_names() -> None:
    reaching = []
    for module, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and absolute(module, node).startswith(
                    "fivepoint_sports"):
                reaching += [f"{module}: {alias.name}" for alias in node.names
                             if alias.name.startswith("_") and alias.name != "__version__"]
    assert not reaching


def test_no_long_function_without_its_reason() -> None:
    long = []
    for module, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                doc = ast.get_docstring(node) or ""
                if lines > MAX_LINES and not re.search(r"\blong because\b", doc, re.I):
                    long.append(f"{module}.{node.name}: {lines} lines")
    assert not long


#: the rooms from the bottom up: a module imports only from its own layer or those below
#: (inside functions too; type-checking imports aside)
LAYERS = (("camera", "geometry", "errors", "media"), ("courts",), ("solve",), ("detect",),
          ("register",), ("frames",), ("outputs",), ("batch",), ("synth", "lab"), ("cli",))


def layer(module: str) -> int:
    room = module.split(".")[1] if module.count(".") else ""
    return next((i for i, rooms in enumerate(LAYERS) if room in rooms), len(LAYERS))


def test_rooms_import_only_from_below() -> None:
    upward = []
    for module, tree in TREES.items():
        guarded = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
                   and "TYPE_CHECKING" in ast.unparse(node.test) for n in ast.walk(node)}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and id(node) not in guarded:
                target = absolute(module, node)
                if target.startswith("fivepoint_sports.") and layer(target) > layer(module):
                    upward.append(f"{module} imports {target}")
    assert not upward
