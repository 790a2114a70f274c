"""The package's layers (docs/architecture.md): no import cycle anywhere in hydrolink, the
library never imports the thesis' studies, and `import hydrolink` stays light (Dask,
pandas, matplotlib and Rerun are imported when used, not before)."""

import ast
import pathlib
import subprocess
import sys
from importlib.machinery import EXTENSION_SUFFIXES

import hydrolink as hl

PKG = pathlib.Path(hl.__file__).parent


def _modules():
    """{dotted name: path} of every module in the package (the compiled _core too: an
    import of it is not one of the package)."""
    out = {}
    for path in PKG.rglob("*"):
        suffix = next((s for s in (".py", *EXTENSION_SUFFIXES) if path.name.endswith(s)), None)
        if suffix is None:
            continue
        parts = ("hydrolink",) + path.relative_to(PKG).parent.parts + (path.name[: -len(suffix)],)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _imports(name, path, known):
    """The hydrolink modules `name` imports anywhere in its file (function bodies too: a
    lazy import is still a dependency), resolved as Python resolves them."""
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    deps = set()
    if path.suffix != ".py":
        return deps
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            deps.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            for a in node.names:  # `from pkg import sub` imports the submodule pkg.sub
                deps.add(f"{mod}.{a.name}" if f"{mod}.{a.name}" in known else mod)
    return {d for d in deps if d in known and d != name}


def _graph():
    known = _modules()
    return {name: _imports(name, path, known) for name, path in known.items()}


def _cycle(graph):
    """One import cycle as a list of modules, or None."""
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                return stack[stack.index(m):] + [m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def test_the_walk_sees_the_package():
    graph = _graph()
    assert {"hydrolink", "hydrolink.simulation", "hydrolink.analysis.roads", "hydrolink.output.recording",
            "hydrolink.thesis.studies"} <= set(graph)
    # the resolution is right: relative, parent-relative and submodule imports
    assert "hydrolink.analysis.roads" in graph["hydrolink"]
    assert "hydrolink.simulation" in graph["hydrolink.thesis.studies"]
    assert "hydrolink.output.plotting" in graph["hydrolink.thesis.studies"]
    assert "hydrolink._core" in graph["hydrolink.analysis.frequency_response"] and not graph["hydrolink._core"]


def test_no_import_cycle():
    assert _cycle(_graph()) is None, " -> ".join(_cycle(_graph()))


def test_the_cycle_finder_finds_one():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_the_library_never_imports_the_thesis():
    offenders = {name: sorted(d for d in deps if d.startswith("hydrolink.thesis"))
                 for name, deps in _graph().items() if not name.startswith("hydrolink.thesis")}
    assert {k: v for k, v in offenders.items() if v} == {}


def test_import_hydrolink_is_light():
    code = ("import sys, hydrolink as hl; "
            "hl.excitation, hl.roads.psd, hl.metrics.weighted_rms, hl.batch.table, hl.distributed.run_batch; "
            "print(sorted(m for m in ('dask', 'pandas', 'matplotlib', 'rerun', 'tqdm', 'hydrolink.thesis', "
            "'hydrolink.output') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**__import__("os").environ, "PYTHONPATH": str(PKG.parent)})
    assert out.stdout.strip() == "[]"


def test_one_gravity():
    assert hl.G == hl.excitation.G == hl.Config.__dataclass_fields__["gravity"].default == 9.81
    assert hl.preset("IC-3").gravity == hl.G


def test_the_readme_layout_and_architecture_match_the_tree():
    import re

    # The checkout, not the installed package (make test runs against site-packages).
    root = pathlib.Path(__file__).resolve().parents[2]
    src = root / "python" / "hydrolink"
    readme = (root / "README.md").read_text()
    layout = readme[readme.index("## Layout"):readme.index("## Benchmarks")]
    for sub in sorted(p.name for p in src.iterdir() if (p / "__init__.py").exists()):
        assert f"python/hydrolink/{sub}/" in layout, sub
    for d in sorted(p.name for p in (root / "cpp" / "include" / "hydrolink").iterdir() if p.is_dir()):
        assert f"{d}/" in layout, d
    block = layout[layout.index("```\n") + 4:layout.rindex("```")]
    named = [one for line in re.findall(r"^(\S.*?)(?:\s{2,}|$)", block, re.M) for one in line.split(", ")]
    assert len(named) >= 12
    for one in named:  # every path the section names exists
        assert (root / one).exists(), one
    arch = (root / "docs" / "architecture.md").read_text()
    for mod in src.rglob("*.py"):
        if mod.name != "__init__.py":
            assert f"{mod.name} " in arch, f"docs/architecture.md does not say what {mod.relative_to(src)} holds"
