"""A name-keyed registry for plug-ins (search variants, proposers, head movers, policies, robots …).

Each kind of plug-in has one `Registry`; a module that implements a plug-in registers it under a
name, and the CLI lists its choices from the registry, so no name is compared in two places::

    HEAD_MOVERS: Registry[MoverFactory] = Registry("head mover")
    HEAD_MOVERS.register("analytic", make_analytic_mover)

    @HEAD_MOVERS.register("neural")
    def make_neural_mover(ctx): ...

    HEAD_MOVERS.get("analytic")  # the factory; BadInputError naming the choices otherwise
"""

from __future__ import annotations

from typing import Callable, Generic, Iterator, TypeVar, overload

from spg.core.errors import BadInputError

T = TypeVar("T")


class UnknownNameError(BadInputError):
    """A name no plug-in was registered under (exit 2); the message lists the registered ones."""

    def __init__(self, kind: str, name: str, known: tuple[str, ...]) -> None:
        self.kind, self.name, self.known = kind, name, known
        super().__init__(f"unknown {kind} {name!r} (choose {', '.join(known) or 'none is registered'})")


class Registry(Generic[T]):
    """Plug-ins of one kind by name, in registration order.

    kind: what is registered, in words ("search variant"); it names the kind in error messages.
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._items: dict[str, T] = {}

    @overload
    def register(self, name: str) -> Callable[[T], T]: ...

    @overload
    def register(self, name: str, item: T) -> T: ...

    def register(self, name: str, item: T | None = None) -> T | Callable[[T], T]:
        """Register `item` under `name` (or, without `item`, return a decorator that does).

        A name may be registered once; registering it again is a programming error (ValueError).
        """

        def add(value: T) -> T:
            if name in self._items:
                raise ValueError(f"{self.kind} {name!r} is registered twice")
            self._items[name] = value
            return value

        return add if item is None else add(item)

    def get(self, name: str) -> T:
        """The plug-in registered under `name`; UnknownNameError (listing the names) otherwise."""
        try:
            return self._items[name]
        except KeyError:
            raise UnknownNameError(self.kind, name, self.names()) from None

    def names(self) -> tuple[str, ...]:
        """The registered names, in registration order."""
        return tuple(self._items)

    def items(self) -> tuple[tuple[str, T], ...]:
        """(name, plug-in) pairs, in registration order."""
        return tuple(self._items.items())

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(tuple(self._items))

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}: {', '.join(self._items)})"
