"""The model's bases. Attributed: an object with Nau3D attributes. Model: read-only after loading —
the model's classes are dataclasses built (and filled) by the loader;
`freeze` then turns every list of a loaded object into a tuple and every dict into a read-only map,
all the way down, and refuses any later assignment to a field. The runtime, scripts and the window
change their own copies, never the loaded project."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from ..errors import Location


class Model:
    """Base of the model's classes: writable while the loader builds them, read-only once frozen."""

    _frozen = False

    def __setattr__(self, name: str, value: Any) -> None:
        if self._frozen:
            raise dataclasses.FrozenInstanceError(
                f"cannot assign to field '{name}' of {type(self).__name__}: a loaded project is read-only (the "
                "runtime changes its own copies)")
        object.__setattr__(self, name, value)

    def __delattr__(self, name: str) -> None:
        if self._frozen:
            raise dataclasses.FrozenInstanceError(f"cannot delete field '{name}': a loaded project is read-only")
        object.__delattr__(self, name)


def freeze(obj: Any) -> Any:
    """`obj` and everything it holds, read-only: Model objects frozen (each once), lists and tuples as
    tuples, dicts as read-only maps, sets as frozensets; other values as they are."""
    return _frozen(obj, set())


def _frozen(value: Any, seen: set[int]) -> Any:
    if isinstance(value, Model):
        if id(value) not in seen and not value._frozen:
            seen.add(id(value))
            for f in dataclasses.fields(value):
                object.__setattr__(value, f.name, _frozen(getattr(value, f.name), seen))
            object.__setattr__(value, "_frozen", True)
        return value
    if isinstance(value, (list, tuple)):
        items = tuple(_frozen(v, seen) for v in value)
        return items if type(value) in (list, tuple) else type(value)(*items)  # named tuples keep their type
    if isinstance(value, (dict, MappingProxyType)):
        return MappingProxyType({k: _frozen(v, seen) for k, v in value.items()})
    if isinstance(value, (set, frozenset)):
        return frozenset(value)
    return value


@dataclass
class Attributed(Model):
    name: str
    type_name: str
    values: dict[str, Any]
    loc: Location | None = None
    explicit: list[str] = field(default_factory=list)

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self.values.get(key, default)
