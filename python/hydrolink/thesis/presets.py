"""The thesis' reading of the five presets (Table 3.2): the tyre that can pull.

The thesis' tyre is a linear point-contact spring-damper with no lift-off (reading notes,
erratum 9), and its own bump studies drive it into tension. A user's :func:`hydrolink.preset`
lifts off (``tyre_lift_off=True``); every study that reproduces a thesis number starts from
these instead, as it keeps the thesis' reading of the gravity roll moment where it applies.
"""

from __future__ import annotations

from .. import config
from ..config import Config


def preset(name: str) -> Config:
    """:func:`hydrolink.preset` with the thesis' linear tyre (``tyre_lift_off=False``)."""
    return config.preset(name).replace(tyre_lift_off=False)
