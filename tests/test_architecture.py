"""The package's layers: each subpackage imports only the layers below it, and nothing imports in a
cycle, neither between units nor between the files (modules) of one unit.

Read from the source with `ast` (every `import`/`from ... import` of `wisemove_sumo`, also those
inside functions and under TYPE_CHECKING), so a new upward import fails here before it tangles the
package.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "wisemove_sumo"

LAYERS: tuple[frozenset[str], ...] = (
    frozenset({"errors"}),
    frozenset({"json_config", "provenance", "resources", "rewards"}),  # the base: no driving in them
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


def module_name(path: Path, package: Path = PACKAGE) -> str:
    """`<package>/world/world.py` -> `wisemove_sumo.world.world`; a package's `__init__.py` -> the package."""
    relative = path.relative_to(package.parent).with_suffix("")
    parts = list(relative.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_module(name: str, package: Path) -> bool:
    """Whether `name` (dotted, from the package's own name) is a module or subpackage of `package`."""
    path = package.parent.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def imports_of(path: Path, package: Path = PACKAGE) -> set[str]:
    """Every module of `package` the file imports (absolute and relative). `from a import b` names
    `a.b` when b is a module of its own, else `a`: the file whose code the import runs."""
    tree = ast.parse(path.read_text(), filename=str(path))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == package.name}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module_name(path, package).split(".")
                base = base[: len(base) - node.level + (1 if path.name == "__init__.py" else 0)]
                module = ".".join(base + ([node.module] if node.module else []))
            elif node.module and node.module.split(".")[0] == package.name:
                module = node.module
            else:
                continue
            for alias in node.names:
                submodule = f"{module}.{alias.name}"
                found.add(submodule if is_module(submodule, package) else module)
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


def module_graph(package: Path = PACKAGE) -> dict[str, set[str]]:
    """Which module imports which, file by file (a package is its `__init__.py`)."""
    graph: dict[str, set[str]] = {}
    for path in package.rglob("*.py"):
        importer = module_name(path, package)
        graph[importer] = {m for m in imports_of(path, package) if m != importer and m != package.name}
    return graph


def cycle_in(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of the graph, as the path that closes it (`a -> b -> a`), or None."""
    state: dict[str, int] = {}  # 1: on the path being followed, 2: done, no cycle through it

    def visit(node: str, path: list[str]) -> list[str] | None:
        state[node] = 1
        for target in sorted(graph.get(node, ())):
            if state.get(target) == 1:
                return [*path[path.index(target) :], target]
            if target not in state and (cycle := visit(target, [*path, target])):
                return cycle
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node, [node])):
            return cycle
    return None


def test_the_units_import_each_other_without_a_cycle():
    cycle = cycle_in(unit_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])


def test_the_modules_of_every_unit_import_each_other_without_a_cycle():
    cycle = cycle_in(module_graph())
    assert cycle is None, "import cycle between files: " + " -> ".join(cycle or [])


def test_the_checker_sees_an_upward_import(tmp_path):
    """The checks above are only as good as the import reader: it must find a function-level import."""
    module = tmp_path / "probe.py"
    module.write_text("def f():\n    from wisemove_sumo.planner.search import MCTS\n    import wisemove_sumo.world\n")
    assert imports_of(module) >= {"wisemove_sumo.planner.search", "wisemove_sumo.world"}


def test_the_checker_sees_a_cycle_between_two_files_of_one_unit(tmp_path):
    """Also through a function-level import; `from <package> import <module>` is read as that module,
    not as the package's `__init__` (which would close a false cycle here)."""
    package = tmp_path / "probe"
    package.mkdir()
    (package / "__init__.py").write_text("from probe.a import A\n")
    (package / "a.py").write_text("from probe import b\nA = 1\n")
    (package / "b.py").write_text("def f():\n    from probe.a import A\n")
    (package / "c.py").write_text("from probe import A\n")
    assert imports_of(package / "a.py", package) == {"probe.b"}
    assert imports_of(package / "c.py", package) == {"probe"}
    assert cycle_in(module_graph(package)) == ["probe.a", "probe.b", "probe.a"]
    (package / "b.py").write_text("B = 2\n")
    assert cycle_in(module_graph(package)) is None
