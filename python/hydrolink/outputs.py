"""Outputs that cost only when used: a run records its states; the derived arrays
(pressures, forces, accelerations, flows, ...) are computed in C++ from them, for all
samples at once, on first access to any of them (``outputs="states"``, the default) or
during the run (``outputs="all"`` or a list of names). Both paths evaluate the same C++
function at the same (t, y), so the arrays are identical bit for bit. The run's validity
findings need the derived arrays: they are found (and the one ModelValidityWarning
emitted) when the arrays are, at the call with ``outputs="all"``, else on first access to
a derived array or to ``res.warnings``.

Which arrays there are is the C++ core's table (``cpp/src/runs/derived_outputs.cpp``):
:data:`DERIVED` and :data:`STATES` read it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Tuple, Union

from . import _core, validity

if TYPE_CHECKING:
    from .validity import Finding

#: The arrays derived from the states (one right-hand-side evaluation a sample), in order.
DERIVED: Tuple[str, ...] = tuple(_core.derived_output_names())
#: The arrays every result holds: t and the states.
STATES: Tuple[str, ...] = tuple(_core.state_output_names())
#: What ``outputs=`` takes: "all", "states" or a sequence of array names.
Outputs = Union[str, Sequence[str]]


def output_names(outputs: object) -> Optional[List[str]]:
    """The C++ form of ``outputs``: None for "all", [] for "states", else the names (each
    one of DERIVED or STATES); ValueError naming ``outputs`` otherwise."""
    if isinstance(outputs, str):
        if outputs == "all":
            return None
        if outputs == "states":
            return []
        names: List[str] = [outputs]
    elif isinstance(outputs, (list, tuple)) and all(isinstance(n, str) for n in outputs):
        names = list(outputs)
    else:
        raise ValueError(f"outputs: expected 'all', 'states' or a list of array names, got {outputs!r}")
    unknown = [n for n in names if n not in DERIVED and n not in STATES]
    if unknown:
        raise ValueError(f"outputs: unknown array {unknown[0]!r} (expected 'all', 'states' or names among "
                         f"{', '.join(DERIVED + STATES)})")
    return names


#: The run's model and inputs, as derive() takes them: (model, road, lateral, longitudinal,
#: rear_road, axle_delays: one per axle, s, or none).
RunInputs = Tuple[_core.VehicleModel, object, object, object, object, Tuple[float, ...]]


class DerivedArrays:
    """Base of hl.Result and hl.FullResult: the arrays a run recorded are attributes (read-only
    numpy views of the C++ result); a derived array the run did not record is computed, with
    every other missing one, on first access (hl.SimulationError if a value is not finite),
    and the run's findings with them (emitted once as a ModelValidityWarning, unless the run
    was made inside hydrolink.validity.collecting()). Pickling computes them first."""

    #: the arrays of this kind of result (a subclass's choice among STATES and DERIVED)
    _ARRAYS: Tuple[str, ...] = ()

    def _hold(self, raw: _core.Result, inputs: RunInputs, emit_as: Optional[str]) -> None:
        self.__dict__["_raw"] = raw
        self.__dict__["_inputs"] = inputs
        # The label the findings are emitted under when first found; None: never (a batch's
        # result, or a run inside validity.collecting(), decided when it ran, not when read).
        self.__dict__["_emit_as"] = None if validity.is_collecting() else emit_as
        self._take()

    def _take(self) -> None:
        arrays: Dict[str, object] = dict(self.__dict__["_raw"].arrays())
        for name in self._ARRAYS:
            if name in arrays and name not in self.__dict__:
                self.__dict__[name] = arrays[name]

    def derive(self) -> None:
        """Compute every derived array not computed yet (for all samples, in C++)."""
        self._derive(stacklevel=2)

    def _derive(self, stacklevel: int) -> None:
        # stacklevel: of the findings' warning, 1 = _derive's caller.
        if "_raw" not in self.__dict__ or all(name in self.__dict__ for name in self._ARRAYS):
            return
        raw: _core.Result = self.__dict__["_raw"]
        model, road, lateral, longitudinal, rear_road, axle_delays = self.__dict__["_inputs"]
        raw.derive(model, list(DERIVED), road, lateral, longitudinal, rear_road, list(axle_delays))
        self._take()
        if self.__dict__.get("_emit_as") is not None:
            self._found(stacklevel=stacklevel + 1)

    if not TYPE_CHECKING:  # hidden from mypy: it would make every attribute name valid
        def __getattr__(self, name: str) -> object:
            # Only called for attributes not found: a derived array not computed yet.
            if name in self._ARRAYS and name in DERIVED and "_raw" in self.__dict__:
                self._derive(stacklevel=2)
                return self.__dict__[name]
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def _found(self, stacklevel: int = 1) -> List[Finding]:
        """The run's findings, found once; the first time, emitted (one ModelValidityWarning)
        unless the run was made inside collecting(). ``stacklevel`` counts from _found's
        caller: 1 points the warning at it."""
        label = self.__dict__.pop("_emit_as", None)  # first: the findings derive what they read
        if "_warnings" not in self.__dict__:
            self.__dict__["_warnings"] = self._findings()
        found: List[Finding] = self.__dict__["_warnings"]
        if label is not None:
            validity.emit(label, found, stacklevel=stacklevel + 1)
        return found

    def _findings(self) -> List[Finding]:
        raise NotImplementedError  # each kind of result names its angles and stations

    def _run_inputs(self) -> Dict[str, object]:
        """The run's inputs by argument name, for the input-coverage check."""
        _, road, lateral, longitudinal, rear_road, _ = self.__dict__["_inputs"]
        given = {"road": road, "lateral": lateral, "longitudinal": longitudinal, "rear_road": rear_road}
        return {k: v for k, v in given.items() if v is not None}

    @property
    def warnings(self) -> List[Finding]:
        """Where the model's assumptions broke during the run (hydrolink.validity.Finding),
        found (and emitted as the run's one hl.ModelValidityWarning) with the derived arrays:
        at the call with ``outputs="all"``, else on first access to one of them or to this."""
        return self._found(stacklevel=2)

    def __getstate__(self) -> Dict[str, object]:
        self.derive()
        self._found()  # while the inputs are here: they are not pickled
        return {k: v for k, v in self.__dict__.items() if k not in ("_raw", "_inputs", "_emit_as")}

    def __setstate__(self, state: Dict[str, object]) -> None:
        self.__dict__.update(state)
