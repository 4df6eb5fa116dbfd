"""The package's layers: each subpackage imports only the layers below it, and nothing imports in a cycle.

Read from the source with `ast` (every `import`/`from ... import` of `wisemove_sumo`, also those
inside functions and under TYPE_CHECKING), so a new upward import fails here before it tangles the
package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "wisemove_sumo"

LAYERS: tuple[frozenset[str], ...] = (
    frozenset({"errors"}),
    frozenset({"json_config", "provenance", "resources", "rewards", "worker_channel"}),  # the base: no driving in them
    frozenset({"verifier"}),
    frozenset({"world"}),
    frozenset({"options", "recording", "intersection_env", "metrics", "shield"}),
    frozenset({"backends"}),
    frozenset({"hierarchy"}),
    frozenset({"planner"}),
    frozenset({"deciders", "evaluation", "training", "execution"}),
    frozenset({"experiments", "benchmarks"}),
    frozenset({"cli", "__main__", "envs", "__init__"}),  # the package face: may import anything
)
"""Bottom to top. A unit (subpackage or top-level module) may import its own layer's other units only
where listed in SAME_LAYER, and any unit of a lower layer."""
SAME_LAYER = {
    ("deciders", "evaluation"),
    ("evaluation", "deciders"),
    ("training", "evaluation"),
    ("training", "deciders"),
    ("execution", "evaluation"),
    ("execution", "training"),
}
"""(importer, imported) pairs allowed within one layer; still checked for cycles."""


def unit_of(module: str) -> str:
    """`wisemove_sumo.world.world` -> `world`; `wisemove_sumo` -> `__init__`."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def module_name(path: Path) -> str:
    relative = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(relative.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports_of(path: Path) -> set[str]:
    """Every wisemove_sumo module the file imports (absolute and relative)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "wisemove_sumo"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module_name(path).split(".")
                base = base[: len(base) - node.level + (1 if path.name == "__init__.py" else 0)]
                found.add(".".join(base + ([node.module] if node.module else [])))
            elif node.module and node.module.split(".")[0] == "wisemove_sumo":
                found.add(node.module)
    return found


def unit_graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {}
    for path in PACKAGE.rglob("*.py"):
        importer = unit_of(module_name(path)) if path.parent != PACKAGE else path.stem
        graph.setdefault(importer, set())
        for module in imports_of(path):
            imported = unit_of(module)
            if imported != importer and module != "wisemove_sumo":
                graph[importer].add(imported)
    return graph


def layer_of(unit: str) -> int:
    for index, layer in enumerate(LAYERS):
        if unit in layer:
            return index
    raise AssertionError(f"{unit!r} is in no layer of LAYERS: add it where it belongs")


def test_every_unit_of_the_package_has_a_layer():
    for unit in unit_graph():
        layer_of(unit)


def test_no_unit_imports_a_layer_above_its_own():
    wrong = sorted(
        f"{importer} imports {imported}"
        for importer, targets in unit_graph().items()
        for imported in targets
        if layer_of(imported) > layer_of(importer)
        or (
            layer_of(imported) == layer_of(importer)
            and (importer, imported) not in SAME_LAYER
            and layer_of(importer) != len(LAYERS) - 1
        )
    )
    assert not wrong, "imports against the layer order:\n" + "\n".join(wrong)


def test_the_units_import_each_other_without_a_cycle():
    graph = unit_graph()
    state: dict[str, int] = {}

    def visit(unit: str, path: list[str]) -> None:
        state[unit] = 1
        for target in sorted(graph.get(unit, ())):
            if state.get(target) == 1:
                pytest.fail("import cycle: " + " -> ".join([*path[path.index(target) :], target]))
            if target not in state:
                visit(target, [*path, target])
        state[unit] = 2

    for unit in sorted(graph):
        if unit not in state:
            visit(unit, [unit])


def test_the_checker_sees_an_upward_import(tmp_path):
    """The checks above are only as good as the import reader: it must find a function-level import."""
    module = tmp_path / "probe.py"
    module.write_text("def f():\n    from wisemove_sumo.planner.search import MCTS\n    import wisemove_sumo.world\n")
    assert imports_of(module) >= {"wisemove_sumo.planner.search", "wisemove_sumo.world"}
