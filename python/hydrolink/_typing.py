"""Array types of the package's signatures (numpy.typing), one place for their names."""

from __future__ import annotations

import os
from typing import Union

import numpy as np
import numpy.typing as npt

#: A float64 array (time histories, grids, spectra).
FloatArray = npt.NDArray[np.float64]
#: An int32 array (damper stages, flags from the core).
IntArray = npt.NDArray[np.int32]
#: A boolean array (cavitation flags, masks).
BoolArray = npt.NDArray[np.bool_]
#: A file to write or read: a str or a path.
PathLike = Union[str, "os.PathLike[str]"]
#: What a seed may be: None (fresh entropy), an int or a numpy SeedSequence.
Seed = Union[None, int, np.random.SeedSequence]
