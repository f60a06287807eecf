"""``lazy``: an array attribute computed on its first read, then kept; assignment replaces it.

The per-step geometry and radio objects hold several (worlds, n, n) arrays of which a step often
reads only a few; computing the rest on demand saves whole passes. The value lives in the
instance attribute ``_<name>`` (``None`` until computed), which code that wants to know whether
an array exists yet may test.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, TypeVar

T = TypeVar("T")


class lazy(Generic[T]):
    """Decorate a method computing the value; it runs at most once per instance."""

    def __init__(self, compute: Callable[[Any], T]) -> None:
        self.compute = compute
        self.slot = "_" + compute.__name__
        self.__doc__ = compute.__doc__

    def __set_name__(self, owner: type, name: str) -> None:
        self.slot = "_" + name

    def __get__(self, obj: Any, owner: type | None = None) -> T:
        if obj is None:
            return self  # type: ignore[return-value]
        value = getattr(obj, self.slot, None)
        if value is None:
            value = self.compute(obj)
            setattr(obj, self.slot, value)
        return value

    def __set__(self, obj: Any, value: T) -> None:
        setattr(obj, self.slot, value)
