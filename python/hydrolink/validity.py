"""When a result or a parameter leaves the range the model was made for.

``ModelValidityWarning`` is the one warning category of hydrolink's validity findings: a
run whose assumptions broke (cavitation in the incompressible fidelity, angles beyond the
small-angle equations, a tyre off the ground, an end stop reached, ...) and a parameter
outside the range any road vehicle of this kind has (a hint that a unit is wrong). It is a
``UserWarning``, so ``warnings.simplefilter("ignore", hl.ModelValidityWarning)`` silences it
and ``"error"`` makes it an exception, as for any Python warning.
"""

from __future__ import annotations

__all__ = ["ModelValidityWarning"]


class ModelValidityWarning(UserWarning):
    """A result or a parameter outside the range the model's equations hold for."""
