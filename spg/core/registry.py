"""A name-keyed registry of plug-ins (search variants, proposers, robots, back-ends …)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Generic, TypeVar

from spg.core.errors import BadInputError

T = TypeVar("T")


class Registry(Generic[T]):
    """Plug-ins by name; the CLI reads its choices from `names()`."""

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._items: dict[str, T] = {}

    def register(self, name: str, item: T) -> T:
        """Add a plug-in under a new name; the item (so it can decorate)."""
        if name in self._items:
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        self._items[name] = item
        return item

    def get(self, name: str) -> T:
        """The plug-in of a name; BadInputError listing the choices otherwise."""
        try:
            return self._items[name]
        except KeyError:
            raise BadInputError(f"unknown {self.kind} {name!r} (choose {', '.join(self.names())})") from None

    def names(self) -> tuple[str, ...]:
        """Registered names, in registration order."""
        return tuple(self._items)

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)
