"""Immutable value types: a subclass of :class:`Value` is a dataclass that behaves as
``@dataclass(frozen=True)``.

A frozen dataclass gets six methods (``__init__``, ``__repr__``, ``__eq__``, ``__hash__``,
``__setattr__``, ``__delattr__``), each compiled from generated source when its module is
imported.  For the few dozen value types of the model description that compiling was most of
the package's own import time, which every command pays (docs/performance.md).  A subclass of
:class:`Value` is made a dataclass with only its generated ``__init__``; the other five are
shared, with the same behaviour:

- instances are equal when they are of the same class and their compared fields are equal
  (compared as one tuple, as dataclasses do), and hash as the tuple of those fields;
- ``repr`` shows the class name and the fields with ``repr=True``;
- assigning or deleting an attribute after ``__init__`` raises
  :class:`dataclasses.FrozenInstanceError`; ``__post_init__`` normalises a field with
  ``object.__setattr__``, as with any frozen dataclass.

:func:`dataclasses.fields`, :func:`dataclasses.replace`, :func:`dataclasses.asdict`, pickling
and copying work as for any dataclass.
"""
from __future__ import annotations

import dataclasses
import typing

_NAMES: dict[type, tuple] = {}


def _names(cls: type) -> tuple:
    """``cls``'s field names: (compared, hashed, shown in repr), worked out once per class."""
    found = _NAMES.get(cls)
    if found is None:
        fields = dataclasses.fields(cls)
        found = _NAMES[cls] = (tuple(f.name for f in fields if f.compare),
                               tuple(f.name for f in fields if (f.compare if f.hash is None else f.hash)),
                               tuple(f.name for f in fields if f.repr))
    return found


@typing.dataclass_transform(frozen_default=True)
class Value:
    """Base of the immutable value types: each subclass, as it is defined, is made a dataclass
    (fields from its annotations, ``dataclasses.field`` and ``__post_init__`` as usual) with
    the comparison, hash, repr and immutability defined here."""

    __slots__ = ()

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        dataclasses.dataclass(eq=False, repr=False)(cls)

    def _values(self, index: int) -> tuple:
        return tuple(getattr(self, name) for name in _names(type(self))[index])

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._values(0) == other._values(0)

    def __hash__(self):
        return hash(self._values(1))

    def __repr__(self):
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in _names(type(self))[2])
        return f"{type(self).__qualname__}({shown})"

    def __setattr__(self, name, value):
        # __init__ sets each field once; nothing may be set after that.
        if name in self.__dict__ or name not in self.__dataclass_fields__:
            raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")
        object.__setattr__(self, name, value)

    def __delattr__(self, name):
        raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")
