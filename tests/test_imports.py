"""The package's import graph has no circle (the layers of ARCHITECTURE.md: a module imports only
what is below it), checked on the source."""

import ast
import pathlib

PACKAGE = pathlib.Path(__file__).resolve().parent.parent / "regolith_ref"


def _graph():
    modules = {p.stem: p for p in PACKAGE.glob("*.py") if p.stem != "__init__"}
    graph = {}
    for name, path in modules.items():
        imported = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("regolith_ref"):
                parts = node.module.split(".")
                if len(parts) > 1:
                    imported.add(parts[1])
                else:
                    imported.update(alias.name for alias in node.names)
            elif isinstance(node, ast.Import):
                imported.update(a.name.split(".")[1] for a in node.names if a.name.startswith("regolith_ref."))
        graph[name] = {m for m in imported if m in modules}
    return graph


def test_no_module_takes_part_in_an_import_circle():
    graph = _graph()
    state = {}

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                raise AssertionError("import circle: " + " → ".join(path[path.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [node])


def test_the_graph_sees_imports_inside_functions():
    """Lazy imports hide circles from Python but not from this test."""
    assert "balanced" in _graph()["kt"]
