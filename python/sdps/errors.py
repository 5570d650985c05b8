"""The exceptions of sdps.

Every error sdps raises on purpose is an :class:`SdpsError`. The three kinds
also derive from the built-in exception that fits them, so ``except ValueError``
and ``except RuntimeError`` keep catching them:

* :class:`InputError` (a :class:`ValueError`): a value, key or file given to sdps
  is invalid;
* :class:`FileFormatError` (a :class:`ValueError`): a data file cannot be read or
  is malformed;
* :class:`SimulationError` (a :class:`RuntimeError`): a simulation could not finish.

Besides the message (``str(exc)``), each exception carries what is known about
the mistake as attributes, ``None`` where it is not known:

* ``key``: the key path of the case (``"motor.tank.volume_m3"``) or the name of
  the argument (``"altitude_m[2]"``) the error is about;
* ``value``: the offending value, as written in the message (a string);
* ``expected``: what was expected instead;
* ``path``: the file the error is about (a string);
* ``line``: the line in that file (from 1).

The Rust extension (``sdps._core``) raises these same classes.
"""

from __future__ import annotations

from typing import Optional

__all__ = ["SdpsError", "InputError", "FileFormatError", "SimulationError"]


class SdpsError(Exception):
    """The base class of the errors of sdps."""

    key: Optional[str]
    value: Optional[str]
    expected: Optional[str]
    path: Optional[str]
    line: Optional[int]

    def __init__(
        self,
        message: str = "",
        *,
        key: Optional[str] = None,
        value: Optional[str] = None,
        expected: Optional[str] = None,
        path: Optional[str] = None,
        line: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.key = key
        self.value = value
        self.expected = expected
        self.path = path
        self.line = line

    def __repr__(self) -> str:
        fields = ", ".join(
            f"{name}={getattr(self, name)!r}"
            for name in ("key", "value", "expected", "path", "line")
            if getattr(self, name) is not None
        )
        message = repr(str(self))
        return f"{type(self).__name__}({message}{', ' + fields if fields else ''})"


class InputError(SdpsError, ValueError):
    """A value, key or file given to sdps is invalid."""


class FileFormatError(SdpsError, ValueError):
    """A data file cannot be read or is malformed."""


class SimulationError(SdpsError, RuntimeError):
    """A simulation could not finish."""
