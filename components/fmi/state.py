"""FMU state of a `CoreSlave`: the whole instance, its core included (docs/fmi-notes.md).

pythonfmu's C++ wrapper keeps whatever the slave's ``_get_fmu_state`` returns
as the fmi2FMUstate, passes it back to ``_set_fmu_state``, and converts it with
the class's ``_fmu_state_to_bytes`` / ``_fmu_state_from_bytes``.

A state is a pickle of every field of the slave instance but its host's. A core
class may name, in ``IMMUTABLE_ATTRIBUTES``, attributes whose objects it
replaces but never changes in place (its parameters, a planned path): a state
keeps those objects by reference, so that saving and restoring copies only what
a step can change. Serializing pickles them too, so the bytes stand alone.

Serialized, a state is a header, the owner, its pickle's length and SHA-256, then
the pickle. The pickle is loaded only once the header, the length, the digest and
the owner check out: a cut, corrupt or foreign state is refused before any of it
is unpickled. The digest finds damage, not forgery: a pickle runs code when
loaded, and a state is trusted like the FMU itself (docs/security.md).
"""

from __future__ import annotations

import hashlib
import pickle
import struct
from typing import Any, NamedTuple

_MAGIC = b"auv-cosim FMU state 1\0"
_SEPARATOR = b"\0"  # after the slave class's name
_LENGTH = struct.Struct("<Q")
_DIGEST = 32  # bytes of a SHA-256


class FmuState:
    """One saved state of one FMU build."""

    __slots__ = ("owner", "fields", "shared", "packed", "problem")

    def __init__(self, owner: bytes, fields: bytes | None, shared: dict[str, Any] | None, packed: bytes = b"",
                 problem: str = "") -> None:
        self.owner = owner  # the slave class by module and name; the module names the build
        self.fields = fields  # pickle of the instance's fields, the core without its immutable attributes
        self.shared = shared  # the core's immutable attributes, by reference
        self.packed = packed  # (fields, shared) as deserialized bytes, unpickled on the first restore
        self.problem = problem  # why deserialized bytes are no state of ours ("" if they are)


class _SplitCore(NamedTuple):
    """A core saved as its class and its mutable attributes (the immutable ones are shared)."""

    cls: type
    attributes: dict[str, Any]


def owner(cls: type) -> bytes:
    """Whose state it is: the slave class by module and name (the module name carries the build digest)."""
    return f"{cls.__module__}.{cls.__qualname__}".encode()


def capture(slave: Any, host_fields: frozenset[str]) -> FmuState:
    """The slave's state now: a pickle of its fields but host_fields, the core's immutable attributes shared."""
    fields = {name: value for name, value in slave.__dict__.items() if name not in host_fields}
    core = fields.get("core")
    shared: dict[str, Any] = {}
    if core is not None and hasattr(core, "__dict__"):  # else (a list, a float) it is pickled whole
        attributes = vars(core)
        shared = {name: attributes[name] for name in getattr(core, "IMMUTABLE_ATTRIBUTES", ()) if name in attributes}
        fields["core"] = _SplitCore(type(core), {name: value for name, value in attributes.items() if name not in shared})
    return FmuState(owner(type(slave)), pickle.dumps(fields, pickle.HIGHEST_PROTOCOL), shared)


def restore(slave: Any, state: FmuState, host_fields: frozenset[str]) -> None:
    """Set exactly the saved fields, each a fresh copy; ValueError if the state is corrupt or of another
    FMU build."""
    if state.problem:
        raise ValueError(state.problem)
    if state.owner != owner(type(slave)):
        raise ValueError(f"it is a state of {state.owner.decode(errors='replace')!r}, "
                         f"not of this FMU build ({owner(type(slave)).decode()})")
    if state.fields is None:
        try:
            state.fields, state.shared = pickle.loads(state.packed)
        except Exception as exc:  # intact bytes that are no state of this build (its digest matched)
            raise ValueError(f"the serialized state does not load: {type(exc).__name__}: {exc}") from None
        state.packed = b""
    fields = pickle.loads(state.fields)
    if isinstance(fields.get("core"), _SplitCore):
        cls, attributes = fields["core"]
        core = fields["core"] = cls.__new__(cls)
        core.__dict__.update(attributes, **state.shared)
    host = {name: value for name, value in slave.__dict__.items() if name in host_fields}
    slave.__dict__.clear()  # none of the fields that appeared after the save survives
    slave.__dict__.update(host, **fields)


def to_bytes(state: FmuState) -> bytes:
    packed = state.packed or pickle.dumps((state.fields, state.shared), pickle.HIGHEST_PROTOCOL)
    return _MAGIC + state.owner + _SEPARATOR + _LENGTH.pack(len(packed)) + _digest(state.owner, packed) + packed


def from_bytes(data: bytes) -> FmuState:
    """The state, its pickle not loaded yet: unpickled only when restored, after the owner check, since
    a state of another build may name modules this process cannot import. Never raises: bytes that are
    no intact state of ours give a state whose restore is refused, saying why."""
    data = bytes(data)
    if not data.startswith(_MAGIC):
        return FmuState(b"", None, None, problem="not an FMU state serialized by an auv-cosim FMU")
    name, separator, rest = data[len(_MAGIC):].partition(_SEPARATOR)
    if not separator or len(rest) < _LENGTH.size + _DIGEST:
        return FmuState(name, None, None, problem="the serialized state is cut short")
    (length,) = _LENGTH.unpack_from(rest)
    digest, packed = rest[_LENGTH.size:_LENGTH.size + _DIGEST], rest[_LENGTH.size + _DIGEST:]
    if len(packed) != length:
        return FmuState(name, None, None, problem=f"the serialized state holds {len(packed)} bytes, "
                                                  f"its header says {length}: it is cut or padded")
    if digest != _digest(name, packed):
        return FmuState(name, None, None, problem="the serialized state is corrupt: its SHA-256 does not match")
    return FmuState(name, None, None, packed)


def _digest(name: bytes, packed: bytes) -> bytes:
    return hashlib.sha256(name + _SEPARATOR + packed).digest()
