"""``ModelValidityWarning``, the one warning category of hydrolink's validity findings, in a
module of its own that imports nothing: the parameter checks (plausibility, imported by
config) and the result checks (validity, which reads configs) both raise it without an
import cycle. ``hl.ModelValidityWarning`` and ``hydrolink.validity.ModelValidityWarning`` are
this class."""

from __future__ import annotations

__all__ = ["ModelValidityWarning"]


class ModelValidityWarning(UserWarning):
    """A result or a parameter outside the range the model's equations hold for: a run whose
    assumptions broke (cavitation in the incompressible fidelity, angles beyond the small-angle
    equations, a tyre off the ground, an end stop reached, ...) or a parameter outside the
    range any road vehicle of this kind has (a hint that a unit is wrong). A ``UserWarning``:
    ``warnings.simplefilter("ignore", hl.ModelValidityWarning)`` silences it."""
