"""One registry of named implementations: mesh readers and signal readers by file extension, road
profile kinds, simulators by vehicle kind (meshio's format-registry pattern, written once).

A :class:`Registry` is a read-only mapping from keys to implementations, filled at import time
(a table given to the constructor, or a decorator on each implementation); a lookup of an unknown
key raises :class:`~models.runtime.errors.InputError` naming the file, the field and the keys
there are.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Generic, TypeVar

from models.runtime.errors import InputError

T = TypeVar("T")


class Registry(Mapping[str, T], Generic[T]):
    """Named implementations of one kind, iterated in sorted order of their keys.

    ``expected``: what a good key is, for the error of an unknown one, with ``{keys}`` standing
    for the registered keys (comma-separated, sorted), e.g. ``"one of {keys}"``.
    ``casefold``: keys are compared in lower case (file extensions).
    ``items``: implementations registered at construction (key -> implementation).
    """

    def __init__(
        self,
        expected: str = "one of {keys}",
        casefold: bool = False,
        items: Mapping[str, T] | None = None,
    ):
        self.expected = expected
        self.casefold = casefold
        self._items: dict[str, T] = {self._key(k): v for k, v in (items or {}).items()}

    def _key(self, key: str) -> str:
        return key.lower() if self.casefold else key

    def register(self, *keys: str) -> Callable[[T], T]:
        """Decorator: register the decorated object under every key of ``keys`` (a later
        registration of a key replaces the earlier)."""

        def add(obj: T) -> T:
            for k in keys:
                self._items[self._key(k)] = obj
            return obj

        return add

    def __getitem__(self, key: str) -> T:
        return self._items[self._key(key)]

    def __delitem__(self, key: str) -> None:
        """Drop ``key`` (a test's temporary registration)."""
        del self._items[self._key(key)]

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._items))

    def __len__(self) -> int:
        return len(self._items)

    def lookup(self, key: str, file: str | Path | None, field: str | None, got: object = None) -> T:
        """The implementation registered under ``key``; an unknown key is bad input of ``file``'s
        ``field`` (:class:`InputError`: expected :attr:`expected` with the keys there are, got
        ``got``, default ``key``)."""
        obj = self._items.get(self._key(key))
        if obj is None:
            expected = self.expected.format(keys=", ".join(self))
            raise InputError(file, field, expected, key if got is None else got)
        return obj
