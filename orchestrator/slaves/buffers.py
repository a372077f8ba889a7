"""Prepared value references and values, one set per direction and type, exchanged in place.

Each instance kind keeps the values it exchanges in these buffers: ctypes
arrays for numbers, so that one batched fmi2Get/Set call per type moves a
whole step's values, and a list of str for Strings.
"""

from __future__ import annotations

import ctypes
from typing import Any

from .description import Variable

# The buffer element of each kind of value (description.TYPES) and the fmi2Get/Set<Accessor> that exchange them.
# An Enumeration is exchanged as its item's value, through the Integer accessors (FMI 2.0, 2.1.7).
CTYPES = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int, "String": ctypes.c_char_p,
          "Enumeration": ctypes.c_int}
ACCESSOR = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String", "Enumeration": "Integer"}


class _Buffers:
    """Prepared value references and values for one direction and one type."""

    def __init__(self, ctype: Any, variables: list[Variable]) -> None:
        n = len(variables)
        self.names = [v.name for v in variables]
        self.slots = {name: i for i, name in enumerate(self.names)}  # name -> index, for set-up in linear time
        self.size = n
        self.refs = (ctypes.c_uint * n)(*[v.value_reference for v in variables])
        self.values: Any = (ctype * n)()

    def call(self, function: Any) -> Any:
        """The prepared FMI call that exchanges these values: function(component, refs, size, values)."""
        return function

    def clear(self) -> None:
        """Every value back to what a new buffer holds (0), for an instance's next run."""
        ctypes.memset(self.values, 0, ctypes.sizeof(self.values))


class _StringBuffers(_Buffers):
    """Strings are held as Python str. The FMU's pointers are valid only until its next call
    (FMI 2.0, 2.1.7), so a get copies them at once; a set passes UTF-8 copies that live until
    the next set."""

    def __init__(self, variables: list[Variable]) -> None:
        super().__init__(ctypes.c_char_p, variables)
        self.raw = self.values
        self.values = [""] * self.size

    def call(self, function: Any) -> Any:
        raw = self.raw

        if function.__name__ == "fmi2GetString":
            def exchange(component: Any, refs: Any, size: int, values: list[str]) -> int:
                status = function(component, refs, size, raw)
                if status <= 1:
                    values[:] = [b.decode("utf-8", "replace") if b is not None else "" for b in raw]
                return status
        else:
            def exchange(component: Any, refs: Any, size: int, values: list[str]) -> int:
                raw[:] = [text.encode("utf-8") for text in values]
                return function(component, refs, size, raw)
        exchange.__name__ = function.__name__
        return exchange

    def clear(self) -> None:
        ctypes.memset(self.raw, 0, ctypes.sizeof(self.raw))
        self.values[:] = [""] * self.size


def fast_view(values: Any) -> Any:
    """A buffer's values as a sequence that Python iterates and indexes at C speed: a memoryview
    in the native format over a ctypes array of numbers, which reads the same memory and so sees
    every later change; anything else (a list of str) as it is."""
    code = getattr(getattr(values, "_type_", None), "_type_", None)
    if isinstance(values, ctypes.Array) and isinstance(code, str) and code in "bBhHiIlLqQfd?":
        return memoryview(values).cast("B").cast(code)
    return values


def make_buffers(kind: str, variables: list[Variable]) -> _Buffers:
    return _StringBuffers(variables) if kind == "String" else _Buffers(CTYPES[kind], variables)
