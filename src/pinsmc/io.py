"""Atomic file writes (a reader never sees a half-written result) and names confined to an output folder.

A write goes to ``.<name>.<pid>.<random>.tmp`` next to the target, then replaces the target in one rename.
A write killed midway (SIGKILL, power loss) leaves its temporary file behind; the next write of the same
target removes those whose writing process no longer exists. The process umask is read once, at import
(from ``/proc/self/status`` on Linux, without changing it), never set around a write: changing it is
process-wide and would race with other threads creating files.

Every name that becomes part of an output path (a scenario's or sweep's ``name``, a controller ``label``)
goes through :func:`confined`: it must be one plain file name, so that the path stays inside its folder.
"""

from __future__ import annotations

import contextlib
import glob
import os
import sys
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO

from pinsmc.errors import InvalidParameterError, echo

MAX_NAME_BYTES = 255
"""Longest file name [bytes, in the file system's encoding] (Linux, macOS and Windows all stop at 255)."""


def file_name_problem(name: object) -> str | None:
    r"""Why ``name`` cannot be one file or folder name inside an output folder; None when it can.

    Refused: a non-string, the empty name, ``.`` and ``..``, a path separator (``/`` or ``\``: an absolute
    path, ``../x``), a NUL or other control character, a name the file system's encoding cannot write, or
    one longer than :data:`MAX_NAME_BYTES`.
    """
    if not isinstance(name, str):
        return f"it is a {type(name).__name__}, not a string"
    if name in ("", ".", ".."):
        return "it is empty" if not name else "it names a folder, not a file in it"
    for char in name:
        if char in "/\\":
            return f"it holds the path separator {char!r}"
        if ord(char) < 0x20 or 0x7F <= ord(char) < 0xA0:
            return f"it holds the control character {char!r}"
    try:
        size = len(os.fsencode(name))
    except UnicodeEncodeError:
        return f"the file system's encoding ({sys.getfilesystemencoding()}) cannot write it"
    if size > MAX_NAME_BYTES:
        return f"it is {size} bytes long, over the {MAX_NAME_BYTES} bytes of a file name"
    return None


def check_file_name(what: str, name: object) -> str:
    """Return ``name`` if it can be one file or folder name, else raise InvalidParameterError naming ``what``."""
    problem = file_name_problem(name)
    if problem is not None:
        raise InvalidParameterError(f"{what} {echo(name)} cannot name a file or folder of the output: {problem}; "
                                    "give a plain name (letters, digits, '_', '-', '.', spaces)")
    return name  # type: ignore[return-value]


def confined(folder: str | os.PathLike[str], name: object, what: str) -> Path:
    """``folder / name``, with ``name`` (``what`` it is, for the message) checked by :func:`check_file_name`.

    The one place where a name from a file or an argument becomes part of an output path: a name that would
    leave ``folder`` (absolute, ``..``, a separator) is refused, never escaped.
    """
    return Path(folder) / check_file_name(what, name)


def _read_umask() -> int:
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    umask = os.umask(0o022)  # no /proc: read it the only portable way, once, at import
    os.umask(umask)
    return umask


UMASK = _read_umask()
"""The process umask when pinsmc was imported; new files get mode ``0o666 & ~UMASK``."""


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "wb", clean: bool = True) -> Iterator[IO]:
    """Open a temporary file next to ``path``; on success it replaces ``path`` in one rename.

    ``clean``: first remove the stale temporaries of ``path`` (a scan of its folder; a caller writing many
    files into one folder, like a sweep's samples, clears that folder once instead).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    if clean:
        remove_stale_temporaries(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=target.parent)
    try:
        os.fchmod(fd, 0o666 & ~UMASK)  # a normal file's permissions, not mkstemp's 0600
        with os.fdopen(fd, mode) as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_write(path: str | os.PathLike[str], writer: Callable[[IO], object], binary: bool = True,
                 clean: bool = True) -> Path:
    """Call ``writer(stream)`` on a temporary file and move it onto ``path`` atomically.

    ``clean``: as for :func:`atomic_open`.
    """
    with atomic_open(path, "wb" if binary else "w", clean) as stream:
        writer(stream)
    return Path(path)


def remove_stale_temporaries(target: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files of interrupted writes of ``target`` whose writer process is gone."""
    target = Path(target)
    return _remove_stale(target.parent.glob(f".{glob.escape(target.name)}.*.tmp"))


def remove_stale_temporaries_in(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files of interrupted writes in ``folder`` whose writer process is gone.

    A temporary file of a process that is still running (another sweep writing the same folder) is left alone.
    """
    return _remove_stale(Path(folder).glob(".*.tmp"))


def _remove_stale(candidates: Iterator[Path]) -> list[Path]:
    removed = []
    for leftover in candidates:
        parts = leftover.name[:-len(".tmp")].rsplit(".", 2)  # .NAME . PID . RANDOM (mkstemp's has no dot)
        if len(parts) == 3 and parts[1].isdigit() and not _alive(int(parts[1])) and leftover.is_file():
            with contextlib.suppress(FileNotFoundError):
                leftover.unlink()
                removed.append(leftover)
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True
