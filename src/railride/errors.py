"""Exceptions raised by railride.

Every error a user can cause is a :class:`RailrideError`, which subclasses
:class:`ValueError`. Its message is one line that names the field, the value
found, its unit and what is allowed, so that the command-line interface can
print it as it is and exit with status 2.

Any other exception the user's input or the machine's state can cause (a missing file, a
full disk, a parser's error: :func:`user_error_types`) is said in one line by
:func:`one_line`; :func:`short_line` keeps every such line short.
"""

import errno
import re
import sys

__all__ = [
    "RailrideError",
    "ParameterError",
    "ConfigError",
    "InputError",
    "OutputError",
    "MissingExtraError",
    "invalid",
    "shorten",
    "SHOWN_CHARS",
    "user_error_types",
    "one_line",
    "short_line",
]

SHOWN_CHARS = 80
"""Longest quoted value a message shows; longer ones are cut to this many characters."""


def shorten(text, limit=SHOWN_CHARS):
    """``text`` (as ``str``) cut to ``limit`` characters, the cut marked by ``...`` and the full length.

    Every value railride quotes in a message passes through here, so that a
    100 MB cell or name never fills the terminal.

    Parameters
    ----------
    text : object
        The value to show (``str(text)`` is shortened).
    limit : int
        Largest number of characters kept.

    Returns
    -------
    str

    Examples
    --------
    >>> shorten("x" * 1000)[-24:]
    'xxxxxx... (1000 chars)'
    >>> len(shorten("x" * 1000).split("...")[0])
    80
    >>> shorten("short")
    'short'
    """
    text = str(text)
    if len(text) <= limit:
        return text
    return f"{text[:limit]}... ({len(text)} chars)"


class RailrideError(ValueError):
    """Base class of all user-facing railride errors."""


class ParameterError(RailrideError):
    """A vehicle or track parameter is out of its physical range."""


class ConfigError(RailrideError):
    """A configuration or study file cannot be read or holds unknown keys."""


class InputError(RailrideError):
    """A speed, frequency grid, point or signal given by the user is invalid."""


class OutputError(RailrideError):
    """An output file or folder cannot be written."""


class MissingExtraError(RailrideError):
    """A command or function needs an optional part of railride that is not installed."""


_DIMENSIONLESS = ("1", "-")
"""The spellings of a dimensionless unit a message leaves out (railride.units.DIMENSIONLESS and the dash of
tables)."""


_RANGE_START = re.compile(r"(>|<|=|!|between\b|at most\b|at least\b|below\b|above\b|finite\b|within\b|from\b)")
"""How an allowed range that names no kind of value begins (``"> 0 and at most 10000"``)."""


def _is_number(value):
    """Whether a value shown in a message reads as a number a unit may follow (``2.5``, ``x = 33.2``, ``nan at
    index 0``, ``[20, 30]``), not as text (a quoted string, true/false, None) or a description ending in a word (``a list``,
    ``shape (3,)``, ``an integer of 1329 bits``)."""
    if isinstance(value, (bool, _np_bool())):
        return False
    if isinstance(value, (int, float)):
        return True
    text = str(value).strip()
    return not text.startswith(("'", '"')) and re.search(r"(\d|nan|inf)[)\]]?$", text) is not None


def _np_bool():
    """numpy's bool type when numpy is imported (this module does not import it), else bool."""
    numpy = sys.modules.get("numpy")
    return numpy.bool_ if numpy is not None else bool


def _allowed_with_unit(allowed, unit):
    """``allowed`` naming ``unit`` once: after its word "number", or before a bare range; an ``allowed`` that is
    neither (a shape, a column name, a choice) is kept as it is, the unit being no part of it."""
    m = re.search(r"\bnumbers?\b", allowed)
    if m:
        return f"{allowed[:m.end()]} [{unit}]{allowed[m.end():]}"
    if _RANGE_START.match(allowed):
        return f"a number [{unit}] {allowed}"
    return allowed


def invalid(field, value, unit, allowed, cls=InputError):
    """Build the one-line error for ``field = value unit``.

    A value that is not a number (text, a quoted string, a description such as ``shape (3,)``) is shown
    without the unit, which goes with what is allowed instead when that is a number or a range:
    ``cg_height = '2081 mm' is invalid: allowed is a number [m] (not text in quotes)``.

    Parameters
    ----------
    field : str
        Name of the field as the user wrote it.
    value : object
        The value found.
    unit : str
        Unit of the value (empty string, ``"1"`` or ``"-"`` for dimensionless: nothing is shown).
    allowed : str
        What is allowed, e.g. ``"> 0"``.
    cls : type, optional
        Exception class to instantiate.

    Returns
    -------
    RailrideError

    Examples
    --------
    >>> str(invalid("speed", -5.0, "km/h", "> 0"))
    'speed = -5.0 km/h is invalid: allowed is > 0'
    >>> str(invalid("natural_frequency_hz", repr("5 Hz"), "Hz", "> 0 and at most 10000"))
    "natural_frequency_hz = '5 Hz' is invalid: allowed is a number [Hz] > 0 and at most 10000"
    """
    unit = "" if unit in _DIMENSIONLESS else unit
    if unit and not _is_number(value):
        value, allowed, unit = shorten(value), _allowed_with_unit(str(allowed), unit), ""
    value = shorten(value)
    shown = f"{value} {unit}".rstrip() if unit else f"{value}"
    return cls(f"{field} = {shown} is invalid: allowed is {allowed}")


def user_error_types():
    """The exception types that are the user's input or the machine's state, never railride's bug.

    :class:`RailrideError`, ``OSError``, ``MemoryError``, ``RecursionError``, ``OverflowError``,
    ``UnicodeError`` and the parsers' errors (TOML, CSV; pandas, pyarrow and zip files only when
    already imported, so that ``railride --help`` imports neither pandas nor pyarrow).

    Returns
    -------
    tuple of type

    Examples
    --------
    >>> issubclass(FileNotFoundError, user_error_types()) and not issubclass(KeyError, user_error_types())
    True
    """
    import csv
    import tomllib

    types = [RailrideError, OSError, MemoryError, RecursionError, OverflowError, UnicodeError,
             tomllib.TOMLDecodeError, csv.Error]
    pandas = sys.modules.get("pandas")
    if pandas is not None:
        types += [pandas.errors.ParserError, pandas.errors.EmptyDataError]
    pyarrow = sys.modules.get("pyarrow")
    if pyarrow is not None:
        types.append(pyarrow.lib.ArrowException)
    zipfile = sys.modules.get("zipfile")
    if zipfile is not None:
        types.append(zipfile.BadZipFile)
    return tuple(types)


def one_line(exc) -> str:
    """The message of ``exc``, one of :func:`user_error_types`, on one line (:func:`short_line`).

    A :class:`RailrideError` is its own message; an ``OSError`` names the file and the error
    code (``EPIPE``, ``ENOSPC`` and ``EBADF`` in words); the others say what kind of input caused them.

    Parameters
    ----------
    exc : BaseException
        The exception.

    Returns
    -------
    str

    Examples
    --------
    >>> one_line(FileNotFoundError(2, "No such file or directory", "x.csv"))
    "cannot read or write 'x.csv': No such file or directory 'x.csv' (ENOENT)"
    """
    if isinstance(exc, RailrideError):
        text = str(exc)
    elif isinstance(exc, OSError):
        where = f" '{shorten(exc.filename)}'" if exc.filename else ""
        name = {errno.EPIPE: "the output pipe was closed", errno.ENOSPC: "no space left on the device",
                errno.EBADF: "standard output or error is closed"}.get(exc.errno)
        text = f"{name or exc.strerror or exc.__class__.__name__}{where}" + (
            f" ({errno.errorcode.get(exc.errno, exc.errno)})" if exc.errno else "")
        text = f"cannot read or write{where}: {text}" if not name else text
    elif isinstance(exc, MemoryError):
        text = "out of memory (MemoryError): the input is too large for this machine"
    elif isinstance(exc, RecursionError):
        text = "the input is nested too deeply (RecursionError)"
    elif isinstance(exc, OverflowError):
        text = f"a number is out of range (OverflowError: {shorten(exc)})"
    elif isinstance(exc, UnicodeError):
        text = f"text that is not UTF-8 ({exc.__class__.__name__}: {shorten(exc)})"
    else:
        text = f"a file cannot be parsed ({exc.__class__.__name__}: {shorten(exc)})"
    return short_line(text)


def _cut_word(word):
    """A word over 80 characters as its first 30 and last 45 (a path keeps its file name), the length between."""
    return f"{word[:30]}...({len(word)} chars)...{word[-45:]}"


def short_line(text) -> str:
    """``text`` on one line: whitespace collapsed, every word (a quoted value, a name) cut to 80 characters,
    2000 in all.

    Parameters
    ----------
    text : object
        The message (``str(text)`` is used).

    Returns
    -------
    str

    Examples
    --------
    >>> short_line("two\\n  lines")
    'two lines'
    >>> short_line("x" * 100)
    'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...(100 chars)...xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'
    """
    text = re.sub(r"\S{81,}", lambda m: _cut_word(m.group(0)), " ".join(str(text).split()))
    return text if len(text) <= 2000 else shorten(text, 2000)
