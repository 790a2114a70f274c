"""Outputs that cost only when used: a run records its states; the derived arrays
(pressures, forces, accelerations, flows, ...) are computed in C++ from them, for all
samples at once, either during the run (``outputs="all"``, the default, or a list of
names) or on first access to any of them (``outputs="states"``). Both paths evaluate the
same C++ function at the same (t, y), so the arrays are identical bit for bit.

Which arrays there are is the C++ core's table (``cpp/src/runs/derived_outputs.cpp``):
:data:`DERIVED` and :data:`STATES` read it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Tuple, Union

from . import _core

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
#: rear_road, rear_delay).
RunInputs = Tuple[_core.VehicleModel, object, object, object, object, float]


class DerivedArrays:
    """Base of hl.Result and hl.FullResult: the arrays a run recorded are attributes (read-only
    numpy views of the C++ result); a derived array the run did not record is computed, with
    every other missing one, on first access (hl.SimulationError if a value is not finite).
    Pickling computes them first."""

    #: the arrays of this kind of result (a subclass's choice among STATES and DERIVED)
    _ARRAYS: Tuple[str, ...] = ()

    def _hold(self, raw: _core.Result, inputs: RunInputs) -> None:
        self.__dict__["_raw"] = raw
        self.__dict__["_inputs"] = inputs
        self._take()

    def _take(self) -> None:
        arrays: Dict[str, object] = dict(self.__dict__["_raw"].arrays())
        for name in self._ARRAYS:
            if name in arrays and name not in self.__dict__:
                self.__dict__[name] = arrays[name]

    def derive(self) -> None:
        """Compute every derived array not computed yet (for all samples, in C++)."""
        if "_raw" not in self.__dict__:
            return
        raw: _core.Result = self.__dict__["_raw"]
        model, road, lateral, longitudinal, rear_road, rear_delay = self.__dict__["_inputs"]
        raw.derive(model, list(DERIVED), road, lateral, longitudinal, rear_road, rear_delay)
        self._take()

    if not TYPE_CHECKING:  # hidden from mypy: it would make every attribute name valid
        def __getattr__(self, name: str) -> object:
            # Only called for attributes not found: a derived array not computed yet.
            if name in self._ARRAYS and name in DERIVED and "_raw" in self.__dict__:
                self.derive()
                return self.__dict__[name]
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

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
        found on first access (hl.simulate reads them at once when it recorded every array,
        to emit its one hl.ModelValidityWarning; a run with fewer ``outputs`` finds them when
        asked, deriving the arrays it needs)."""
        if "_warnings" not in self.__dict__:
            self.__dict__["_warnings"] = self._findings()
        found: List[Finding] = self.__dict__["_warnings"]
        return found

    def __getstate__(self) -> Dict[str, object]:
        self.derive()
        self.warnings  # noqa: B018  (found while the inputs are here: they are not pickled)
        return {k: v for k, v in self.__dict__.items() if k not in ("_raw", "_inputs")}

    def __setstate__(self, state: Dict[str, object]) -> None:
        self.__dict__.update(state)
