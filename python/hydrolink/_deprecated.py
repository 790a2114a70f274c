"""Old names kept for one release: each use warns (DeprecationWarning) and names the new one.
The one mechanism for every renamed function, module attribute, result field and value."""

from __future__ import annotations

import functools
import warnings
from typing import TYPE_CHECKING, Callable, Dict, Tuple, TypeVar

if TYPE_CHECKING:  # typing.ParamSpec is Python >= 3.10; the annotations are never evaluated
    from typing import ParamSpec

    _P = ParamSpec("_P")
    _R = TypeVar("_R")


def warn(old: str, new: str, stacklevel: int = 3) -> None:
    warnings.warn(f"{old} is deprecated and will be removed in the next release; use {new}",
                  DeprecationWarning, stacklevel=stacklevel)


def function(new: Callable[_P, _R], old_name: str, new_name: str) -> Callable[_P, _R]:
    """``new`` under its old name: warns, then calls it with the same arguments."""

    @functools.wraps(new)
    def alias(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        warn(old_name, new_name)
        return new(*args, **kwargs)

    alias.__doc__ = f"Deprecated: use {new_name}."
    return alias


def attribute(new_attr: str, old_name: str, new_name: str) -> property:
    """A read-only property ``old_name`` that warns and returns ``self.<new_attr>``."""

    def get(self: object) -> object:
        warn(old_name, new_name)
        return getattr(self, new_attr)

    return property(get, doc=f"Deprecated: use {new_name}.")


def module_getattr(module: str, aliases: Dict[str, Tuple[str, object]]) -> Callable[[str], object]:
    """A module ``__getattr__`` (PEP 562) serving {old name: (new name, object)} with a warning."""

    def __getattr__(name: str) -> object:
        if name in aliases:
            new_name, obj = aliases[name]
            warn(f"{module}.{name}", f"{module}.{new_name}")
            return obj
        raise AttributeError(f"module {module!r} has no attribute {name!r}")

    return __getattr__
