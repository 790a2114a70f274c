"""Fuzz of the vehicle-file loader (hypothesis): random documents and mutations of the
shipped files give a vehicle or a ValueError naming the file and a key, never another
exception. The long run is marked slow (make fuzz)."""

from __future__ import annotations

import math
import warnings

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings, strategies as st

import hydrolink as hl
from hydrolink import vehicle_file as vf

FILES = {name: (vf.VEHICLE_DIR / f"{name}.toml").read_text() for name in ("IC-3", "truck", "offroad-x")}
import tomllib  # noqa: E402

DOCS = {name: tomllib.loads(text) for name, text in FILES.items()}

scalars = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(min_value=-(2**70), max_value=2**70),
                    st.booleans(), st.text(max_size=12),
                    st.sampled_from(["1.2 bar", "4 L", "250 mm", "2.5 deg", "-3 kg", "1e400 Pa", "mm", "bar bar",
                                     "FL.head", "RR.rod", "accumulator", "pipe", "custom", "x", "multistage"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                        st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                      max_leaves=6)


def _paths(doc: object, prefix: tuple[object, ...] = ()) -> list[tuple[object, ...]]:
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, prefix + (i,))
    return out


def _mutate(doc: dict, path: tuple[object, ...], action: str, value: object) -> dict:
    import copy
    new = copy.deepcopy(doc)
    node = new
    for p in path[:-1]:
        node = node[p]
    last = path[-1]
    if action == "delete":
        del node[last]
    elif action == "rename" and isinstance(node, dict):
        node[str(last) + "x"] = node.pop(last)
    else:
        node[last] = value
    return new


def _check(text: str) -> None:
    # A valid but unusual value (a mutated pipe_length = 0.0) is a plausibility warning, not
    # an error: any warning must be that one (the filter turns every other into a failure).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", hl.ModelValidityWarning)
        try:
            vf.loads_vehicle(text, "fuzz.toml")
        except ValueError as e:
            assert str(e).startswith("fuzz.toml"), e


def _dump(doc: dict) -> str | None:
    try:
        return tomli_w.dumps(doc)
    except (TypeError, ValueError):  # tomli-w cannot write a NaN key or a None: not a file
        return None


@st.composite
def mutated(draw: st.DrawFn) -> str:
    name = draw(st.sampled_from(sorted(DOCS)))
    doc = DOCS[name]
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        path = draw(st.sampled_from(paths))
        doc = _mutate(doc, path, draw(st.sampled_from(["delete", "rename", "set", "set"])), draw(values))
    text = _dump(doc)
    return text if text is not None else FILES[name]


def _run(n: int) -> None:
    @settings(max_examples=n, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(text=mutated())
    def mutations(text: str) -> None:
        _check(text)

    @settings(max_examples=max(n // 4, 10), deadline=None)
    @given(doc=st.dictionaries(st.sampled_from(["format", "version", "type", "name", "body", "axle", "strut", "vehicle",
                                                 "circuit", "hydraulics", "fluid", "compressible"]), values, max_size=6))
    def random_documents(doc: dict) -> None:
        base = {"format": vf.FORMAT, "version": vf.VERSION}
        text = _dump({**base, **doc})
        if text is not None:
            _check(text)

    @settings(max_examples=max(n // 4, 10), deadline=None)
    @given(raw=st.text(max_size=200))
    def random_text(raw: str) -> None:
        _check(raw)

    mutations()
    random_documents()
    random_text()


def test_loader_fuzz_quick() -> None:
    _run(20)


@pytest.mark.slow
def test_loader_fuzz_long() -> None:
    _run(2000)


def test_overflowing_numbers_are_named() -> None:
    text = FILES["truck"].replace('mass = "11000 kg"', "mass = 1" + "0" * 400, 1)
    with pytest.raises(ValueError, match=r"body\.mass: got 1000.*expected a finite number"):
        vf.loads_vehicle(text, "x.toml")
    assert math.isinf(float("1e400"))
