"""python/hydrolink/_core.pyi names what the compiled module has: every public class and
function on both sides (a renamed binding fails here), and every stubbed member of a class
on the runtime class. Signatures and types are checked by mypy.stubtest in `make lint`
(tests/stubtest-allowlist.txt, whose class-wide entries this test makes up for)."""

from __future__ import annotations

import ast
from pathlib import Path

import hydrolink._core as core

STUB = Path(__file__).resolve().parents[2] / "python" / "hydrolink" / "_core.pyi"
# Set by the exception translator on each raised instance, not on the class.
INSTANCE_ONLY = {("SimulationError", "t"), ("SimulationError", "flag"), ("SimulationError", "state")}


def _stub() -> dict[str, set[str]]:
    out = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)) and not node.name.startswith("_"):
            if any(isinstance(d, ast.Name) and d.id == "type_check_only" for d in getattr(node, "decorator_list", [])):
                continue  # a stub-only name (ResultArrays)
            members = set()
            for item in getattr(node, "body", []) if isinstance(node, ast.ClassDef) else []:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            out[node.name] = members
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):  # a module constant
            out[node.target.id] = set()
    return out


def test_the_stub_names_every_binding_and_no_other():
    stub = set(_stub())
    runtime = {n for n in dir(core) if not n.startswith("_")}
    assert runtime - stub == set(), f"in hydrolink._core but not in _core.pyi: {sorted(runtime - stub)}"
    assert stub - runtime == set(), f"in _core.pyi but not in hydrolink._core: {sorted(stub - runtime)}"


def test_every_stubbed_member_exists():
    for name, members in _stub().items():
        obj = getattr(core, name)
        missing = [m for m in members if not hasattr(obj, m) and (name, m) not in INSTANCE_ONLY
                   and not m.startswith("_")]
        assert not missing, f"_core.pyi: {name} has no {missing} at run time"
