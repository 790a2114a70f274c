"""Old names kept for one release: each use warns (DeprecationWarning) and names the new one.
The one mechanism for every renamed function, module attribute, result field and value."""

from __future__ import annotations

import functools
import warnings
from typing import Any, Callable, Dict, Tuple


def warn(old: str, new: str, stacklevel: int = 3) -> None:
    warnings.warn(f"{old} is deprecated and will be removed in the next release; use {new}",
                  DeprecationWarning, stacklevel=stacklevel)


def function(new: Callable, old_name: str, new_name: str) -> Callable:
    """``new`` under its old name: warns, then calls it with the same arguments."""

    @functools.wraps(new)
    def alias(*args, **kwargs):
        warn(old_name, new_name)
        return new(*args, **kwargs)

    alias.__doc__ = f"Deprecated: use {new_name}."
    return alias


def attribute(new_attr: str, old_name: str, new_name: str) -> property:
    """A read-only property ``old_name`` that warns and returns ``self.<new_attr>``."""

    def get(self):
        warn(old_name, new_name)
        return getattr(self, new_attr)

    return property(get, doc=f"Deprecated: use {new_name}.")


def module_getattr(module: str, aliases: Dict[str, Tuple[str, Any]]) -> Callable[[str], Any]:
    """A module ``__getattr__`` (PEP 562) serving {old name: (new name, object)} with a warning."""

    def __getattr__(name: str):
        if name in aliases:
            new_name, obj = aliases[name]
            warn(f"{module}.{name}", f"{module}.{new_name}")
            return obj
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__
