"""The shape of the code, checked from its source with `ast` (no import of nauscat needed): no import
circles among nauscat's modules, no private (`_name`) name used across modules, no module over 500
lines, no function over 60 lines (argparse tables and templates excepted, by name) and no class with
more than 15 public methods."""
from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "nauscat"
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 60
MAX_PUBLIC_METHODS = 15
# functions that are one table or one template, long because what they list is long
TABLES = {
    ("cli/parser.py", "build_parser"),  # the argparse table of every command and option
    ("comparison/report.py", "render_html"),  # the diff report's HTML template
}


def modules(package: Path = PACKAGE) -> dict[str, tuple[Path, bool]]:
    """Dotted module name -> (file, whether it is a package's __init__)."""
    out = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package.parent).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return out


def resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str | None:
    if node.level == 0:
        return node.module
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def type_checking_only(tree: ast.AST) -> set[int]:
    """Nodes under `if TYPE_CHECKING:` (never imported at run time)."""
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip.update(id(n) for child in node.body for n in ast.walk(child))
    return skip


def import_graph(package: Path = PACKAGE) -> tuple[dict[str, set[str]], list[tuple[str, str, str]]]:
    """Every import of a nauscat module by another, at any depth (a function's lazy import is an
    import too), and every private name one module takes from another (imported, or read as
    `module._name`)."""
    mods = modules(package)
    graph: dict[str, set[str]] = {name: set() for name in mods}
    private = []
    for name, (path, is_package) in mods.items():
        tree = ast.parse(path.read_text())
        skip = type_checking_only(tree)
        aliases = {}
        for node in ast.walk(tree):
            if id(node) in skip:
                continue
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name in mods:
                        graph[name].add(a.name)
                        if a.asname:
                            aliases[a.asname] = a.name
            elif isinstance(node, ast.ImportFrom):
                target = resolve(name, is_package, node)
                if not target or target.split(".")[0] != "nauscat":
                    continue
                for a in node.names:
                    if f"{target}.{a.name}" in mods:
                        graph[name].add(f"{target}.{a.name}")
                        aliases[a.asname or a.name] = f"{target}.{a.name}"
                    else:
                        graph[name].add(target)
                        if a.name.startswith("_") and not a.name.startswith("__"):
                            private.append((name, target, a.name))
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases
                    and aliases[node.value.id] != name and node.attr.startswith("_")
                    and not node.attr.startswith("__")):
                private.append((name, aliases[node.value.id], node.attr))
    return graph, private


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_the_checker_sees_a_circle_and_a_private_import(tmp_path):
    """The checks below can fail: two modules that import each other, one taking a private name."""
    pkg = tmp_path / "nauscat"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from .b import _helper\n")
    (pkg / "b.py").write_text("def _helper():\n    from . import a\n")
    graph, private = import_graph(pkg)
    assert cycles(graph) == [["nauscat.a", "nauscat.b"]]
    assert private == [("nauscat.a", "nauscat.b", "_helper")]


def test_no_import_circles():
    graph, _ = import_graph()
    assert len(graph) > 50  # the walk found the package
    assert cycles(graph) == []


# render/'s layers, lowest first: a module imports from its own layer or those below
RENDER_LAYERS = ("gl", "resources", "scripting", "execution")


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    """Imports from a render/ layer above the importer's own."""
    upward = []
    for a, targets in graph.items():
        for b in targets:
            pa, pb = a.split("."), b.split(".")
            if pa[:2] == pb[:2] == ["nauscat", "render"] and len(pa) > 3 and len(pb) > 3:
                if RENDER_LAYERS.index(pb[2]) > RENDER_LAYERS.index(pa[2]):
                    upward.append(f"{a} -> {b}")
    return sorted(upward)


def test_render_layers_import_only_downwards():
    graph, _ = import_graph()
    assert upward_imports({"nauscat.render.gl.x": {"nauscat.render.execution.y"}}) == [
        "nauscat.render.gl.x -> nauscat.render.execution.y"]  # the check sees one
    assert upward_imports(graph) == []


def test_no_private_names_across_modules():
    _, private = import_graph()
    assert private == [], "\n".join(f"{a} uses {b}.{n}" for a, b, n in private)


def test_no_module_is_over_500_lines():
    long = {str(path.relative_to(PACKAGE)): n for path, _ in modules().values()
            if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES}
    assert long == {}


def test_no_function_is_over_60_lines():
    long = {}
    for path, _ in modules().values():
        rel = str(path.relative_to(PACKAGE))
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and (rel, node.name) not in TABLES:
                n = node.end_lineno - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    long[f"{rel} {node.name}"] = n
    assert long == {}


def test_no_class_has_more_than_15_public_methods():
    big = {}
    for path, _ in modules().values():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef):
                public = [f.name for f in node.body if isinstance(f, (ast.FunctionDef, ast.AsyncFunctionDef))
                          and not f.name.startswith("_")]
                if len(public) > MAX_PUBLIC_METHODS:
                    big[f"{path.relative_to(PACKAGE)} {node.name}"] = len(public)
    assert big == {}
