"""One registry of named implementations: file readers by extension, road profile kinds,
simulators by vehicle kind (meshio's format-registry pattern, written once).

A :class:`Registry` maps keys to callables, registered with a decorator at import time; a
lookup of an unknown key raises :class:`~models.runtime.errors.InputError` naming the file, the
field and the keys there are.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Generic, TypeVar

from models.runtime.errors import InputError

T = TypeVar("T")


class Registry(Generic[T]):
    """Named implementations of one kind (``what``: e.g. "a signal file format").

    ``casefold``: keys are compared in lower case (file extensions).
    """

    def __init__(self, what: str, casefold: bool = False):
        self.what = what
        self.casefold = casefold
        self._items: dict[str, T] = {}

    def _key(self, key: str) -> str:
        return key.lower() if self.casefold else key

    def register(self, *keys: str) -> Callable[[T], T]:
        """Decorator: register the decorated object under every key of ``keys``."""

        def add(obj: T) -> T:
            for k in keys:
                self._items[self._key(k)] = obj
            return obj

        return add

    def __contains__(self, key: object) -> bool:
        return isinstance(key, str) and self._key(key) in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._items))

    def __len__(self) -> int:
        return len(self._items)

    def get(self, key: str, default: T | None = None) -> T | None:
        """The implementation registered under ``key``, or ``default``."""
        return self._items.get(self._key(key), default)

    def lookup(self, key: str, file: str | Path | None, field: str | None) -> T:
        """The implementation registered under ``key``; an unknown key is bad input of ``file``'s
        ``field`` (:class:`InputError` listing the keys there are)."""
        obj = self._items.get(self._key(key))
        if obj is None:
            raise InputError(file, field, f"{self.what}: one of {', '.join(self)}", key)
        return obj
