"""Generates the C++ core's preset table from the vehicle files the Python package ships.

    python generate_presets.py OUT.cpp HEADER... -- VEHICLE.toml...

The five thesis presets (Table 3.2 on the bus of Table 3.1) live in one place only:
python/hydrolink/vehicles/<name>.toml, which hl.preset(name) reads. CMake runs this script
at build time (CMakeLists.txt, add_custom_command) to write the table behind the C++
preset(name) (cpp/src/vehicles/presets.cpp), so the C++ tests run the numbers of the files.
The generated file lives in the build tree, never in git.

Each table of a file maps to the C++ struct fields of the same names, read from the
struct definitions in the headers given (so a field added to a struct and to the files
needs nothing here): [vehicle] -> Design::vehicle (VehicleParams), [fluid] -> FluidParams,
[strut] -> both struts (StrutParams), [pipe] -> PipeParams (pipe_length -> length,
pipe_diameter -> diameter), [compressible] -> CompressibleParams. The strings are mapped
as the Python loader (python/hydrolink/vehicle_file.py, config.py) maps them: layout
"auto" | "unconnected" | "roll", damper "fixed", gas_model "polytropic" | "thermal".
Anything else (an unknown key, a unit string, a value of the wrong type) stops the build
with a message naming the file and the key path. Only the standard library: tomllib
(Python 3.11; the tomli backport before it).
"""

from __future__ import annotations

import difflib
import math
import os
import re
import sys
from pathlib import Path
from typing import Any, Dict, List, NoReturn, Tuple

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - the build requirements name tomli for Python < 3.11
    try:
        import tomli as tomllib
    except ImportError:
        sys.exit(f"generate_presets.py: Python {sys.version.split()[0]} ({sys.executable}) has no tomllib "
                 "(Python >= 3.11) and no tomli: pip install tomli, or configure CMake with "
                 "-DPython_EXECUTABLE=<a Python >= 3.11>")

FORMAT, VERSION = "hydrolink-vehicle", 1
# [table] -> (the Design member, its struct); a struct's fields are read from the headers.
TABLES = {"vehicle": ("vehicle", "VehicleParams"), "fluid": ("fluid", "FluidParams"),
          "strut": ("struts", "StrutParams"), "pipe": ("pipe", "PipeParams"),
          "compressible": ("compressible", "CompressibleParams")}
# The file's key where it is not the field's name (the roll-plane format's flat Config names).
RENAMED = {"pipe": {"pipe_length": "length", "pipe_diameter": "diameter"}}
TOP_KEYS = ("format", "version", "type", "name", "description", "layout", "damper")
# Config.layout (python/hydrolink/config.py) -> Design::layout; "auto" is resolved below.
LAYOUTS = {"unconnected": "unconnected", "roll": "roll-interconnected"}
FIELD_TYPES = ("double", "int", "bool", "PerSide", "std::vector<GasModel>")


class GenerationError(Exception):
    pass


def fail(file: Path, key: str, message: str) -> NoReturn:
    raise GenerationError(f"{file}: {key}: {message}" if key else f"{file}: {message}")


def struct_fields(headers: List[Path]) -> Tuple[Dict[str, Dict[str, str]], Dict[str, str]]:
    """{struct: {field: C++ type}} of the plain parameter structs and {"polytropic":
    "GasModel::kPolytropic", ...} from the GasModel enum, read from the headers."""
    structs: Dict[str, Dict[str, str]] = {}
    gas_models: Dict[str, str] = {}
    for h in headers:
        text = re.sub(r"//[^\n]*", "", h.read_text())
        for m in re.finditer(r"\bstruct\s+(\w+)\s*\{(.*?)\n\};", text, re.S):
            name, body = m.group(1), m.group(2)
            if name not in {s for _, s in TABLES.values()}:
                continue
            fields: Dict[str, str] = {}
            for stmt in (s.strip() for s in body.split(";")):
                if not stmt:
                    continue
                f = re.fullmatch(r"(double|int|bool|PerSide|std::vector<GasModel>)\s+(\w+)\s*\{.*\}", stmt, re.S)
                if not f:
                    raise GenerationError(f"{h}: struct {name}: cannot read the member {stmt!r}: expected "
                                          f"'<type> <name>{{default}};' with a type of {', '.join(FIELD_TYPES)} "
                                          "(a new kind of member needs a rule in cpp/tools/generate_presets.py)")
                fields[f.group(2)] = f.group(1)
            structs[name] = fields
        e = re.search(r"enum\s+class\s+GasModel\s*:\s*int\s*\{(.*?)\};", text, re.S)
        if e:
            for enumerator in re.findall(r"\bk(\w+)\s*=", e.group(1)):
                gas_models[enumerator.lower()] = f"GasModel::k{enumerator}"
    missing = [s for _, s in TABLES.values() if s not in structs]
    if missing or not gas_models:
        raise GenerationError(f"the headers {', '.join(map(str, headers))} define no {', '.join(missing) or 'GasModel'}")
    return structs, gas_models


def unknown_key(file: Path, key: str, known: List[str], what: str) -> NoReturn:
    name = key.rsplit(".", 1)[-1]
    near = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    fail(file, key, f"unknown key ({what}; known: {', '.join(known)}){hint}. A key the vehicle files gain needs "
                    "the C++ field of the same name (cpp/include/hydrolink/) or a rule in cpp/tools/generate_presets.py")


def number(file: Path, key: str, v: Any) -> str:
    """A C++ double literal that reads back as exactly the file's value."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        hint = (" (the build reads the preset files without a units library: give the SI number)"
                if isinstance(v, str) else "")
        fail(file, key, f"got {v!r}: expected a number{hint}")
    x = float(v)
    if math.isnan(x):
        fail(file, key, "got nan: expected a number")
    if math.isinf(x):
        return ("-" if x < 0 else "") + "std::numeric_limits<double>::infinity()"
    return repr(x)  # the shortest decimal that round-trips: the compiler reads back the same double


def per_side(file: Path, key: str, v: Any) -> Tuple[Any, Any]:
    if isinstance(v, list):
        if len(v) != 2:
            fail(file, key, f"got {v!r}: expected a number or a [left, right] pair")
        return (v[0], v[1])
    return (v, v)


def field_value(file: Path, key: str, ctype: str, v: Any, gas_models: Dict[str, str]) -> str:
    if ctype == "double":
        return number(file, key, v)
    if ctype == "int":
        if isinstance(v, bool) or not isinstance(v, int):
            fail(file, key, f"got {v!r}: expected an integer")
        return str(v)
    if ctype == "bool":
        if not isinstance(v, bool):
            fail(file, key, f"got {v!r}: expected true or false")
        return "true" if v else "false"
    if ctype == "PerSide":
        left, right = per_side(file, key, v)
        return f"{{{number(file, key + '[left]', left)}, {number(file, key + '[right]', right)}}}"
    assert ctype == "std::vector<GasModel>"
    models = v if isinstance(v, list) else [v]
    if not models or len(models) > 2 or any(m not in gas_models for m in models):
        fail(file, key, f"got {v!r}: expected one of {', '.join(map(repr, gas_models))} or a [left, right] pair")
    return "{" + ", ".join(gas_models[m] for m in models) + "}"


def table(file: Path, data: Dict[str, Any], key: str) -> Dict[str, Any]:
    t = data.get(key, {})
    if not isinstance(t, dict):
        fail(file, key, f"got {t!r}: expected a table [{key}]")
    return t


def preset_code(file: Path, structs: Dict[str, Dict[str, str]], gas_models: Dict[str, str]) -> List[str]:
    """The statements that build the file's Design d."""
    try:
        data = tomllib.loads(file.read_text())
    except tomllib.TOMLDecodeError as e:
        fail(file, "", f"not valid TOML: {e}")
    for k in data:
        if k not in TOP_KEYS and k not in TABLES:
            unknown_key(file, k, list(TOP_KEYS) + list(TABLES), "a roll-plane vehicle file's top level")
    if data.get("format") != FORMAT or data.get("version") != VERSION or data.get("type") != "roll-plane":
        fail(file, "", f"expected format = {FORMAT!r}, version = {VERSION}, type = 'roll-plane' (a preset is a "
                       f"roll-plane vehicle), got {data.get('format')!r}, {data.get('version')!r}, {data.get('type')!r}")
    name = data.get("name")
    if name != file.stem:
        fail(file, "name", f"got {name!r}: expected {file.stem!r}, the file's name (preset({file.stem!r}) finds it by it)")
    lines = [f"d.name = {cpp_string(name)};"]
    rod_side_area = (0.0, 0.0)  # StrutParams' default: single-acting
    for section, (member, struct) in TABLES.items():
        fields = structs[struct]
        renamed = RENAMED.get(section, {})
        known = [k for k in (list(renamed) + list(fields)) if k not in renamed.values()]
        for k, v in table(file, data, section).items():
            kp = f"{section}.{k}"
            field = renamed.get(k, k)
            if field not in fields or (k not in renamed and k in renamed.values()):
                unknown_key(file, kp, known, f"the C++ {struct} has no field {field!r}")
            if section == "strut":  # one value for both struts, or [left, right]
                if k == "rod_side_area":
                    rod_side_area = per_side(file, kp, v)
                for s, x in enumerate(per_side(file, kp, v)):
                    lines.append(f"d.{member}[{s}].{field} = "
                                 f"{field_value(file, f'{kp}[{SIDES[s]}]', fields[field], x, gas_models)};")
            else:
                lines.append(f"d.{member}.{field} = {field_value(file, kp, fields[field], v, gas_models)};")
    layout = data.get("layout", "auto")
    if layout == "auto":  # Config.hydraulic_layout: interconnected when both struts have an annulus
        layout = "roll" if min(float(a) for a in rod_side_area) > 0.0 else "unconnected"
    if layout not in LAYOUTS:
        fail(file, "layout", f"got {layout!r}: expected 'auto', 'unconnected' or 'roll'")
    lines.append(f"d.layout = {cpp_string(LAYOUTS[layout])};")
    damper = data.get("damper", "fixed")
    for s, x in enumerate(per_side(file, "damper", damper)):
        if x != "fixed" and x != {"type": "fixed"}:
            fail(file, f"damper[{SIDES[s]}]", f"got {x!r}: the preset generator builds the fixed orifice only "
                                               "(damper = 'fixed'; another damper needs a rule in cpp/tools/generate_presets.py)")
    lines.append("d.dampers = {DamperSpec{}, DamperSpec{}};  // the fixed orifice")
    return lines


SIDES = ("left", "right")


def cpp_string(s: str) -> str:
    if not re.fullmatch(r"[A-Za-z0-9 _.\-]*", s):
        raise GenerationError(f"name {s!r}: expected letters, digits, ' ', '_', '.', '-'")
    return f'"{s}"'


def generate(headers: List[Path], files: List[Path]) -> str:
    structs, gas_models = struct_fields(headers)
    src = [f"// Generated by cpp/tools/generate_presets.py from {', '.join(f.name for f in files)}",
           "// (python/hydrolink/vehicles/): do not edit; edit the vehicle files.",
           '#include "hydrolink/vehicles/preset_table.hpp"', "", "#include <limits>", "",
           "namespace hydrolink {", "namespace detail {", "", "std::vector<Design> preset_designs() {",
           "  std::vector<Design> presets;"]
    for f in files:
        src += ["  {", f"    // {f.name}", "    Design d;"]
        src += [f"    {line}" for line in preset_code(f, structs, gas_models)]
        src += ["    presets.push_back(d);", "  }"]
    src += ["  return presets;", "}", "", "}  // namespace detail", "}  // namespace hydrolink", ""]
    return "\n".join(src)


def main(argv: List[str]) -> int:
    if len(argv) < 4 or "--" not in argv:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    sep = argv.index("--")
    out, headers, files = Path(argv[1]), [Path(a) for a in argv[2:sep]], [Path(a) for a in argv[sep + 1:]]
    try:
        text = generate(headers, files)
    except (GenerationError, OSError) as e:
        print(f"generate_presets.py: {e}", file=sys.stderr)
        return 1
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, out)  # whole or not at all
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
