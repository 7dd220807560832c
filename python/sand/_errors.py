"""sand's exceptions: one hierarchy under sand.Error.

sand.Error (a ValueError) is what every check of the package, the compiled module and the C++
library raises for bad input, each message one line naming the argument. Below it:

    MissingFileError  an input file that does not exist (also a FileNotFoundError, as
                      Python's own open() raises, with errno and filename set)
    SweepError        sweep() ran, but some collisions failed (its .stats holds the counts)

so `except sand.Error` catches all of them, and `except ValueError` what it caught before.
"""
from __future__ import annotations

import errno as _errno
import os as _os
from typing import Any, Dict, Union

from ._sand import Error

PathLike = Union[str, "_os.PathLike[str]"]


class MissingFileError(Error, FileNotFoundError):
    """An input file that does not exist (errno ENOENT, filename set)."""

    def __init__(self, path: str, what: str) -> None:
        msg = f"{what} '{path}': no such file"
        Error.__init__(self, msg)
        self.errno = _errno.ENOENT
        self.strerror = msg
        self.filename = path

    def __str__(self) -> str:
        return self.strerror


class SweepError(Error):
    """Some collisions of a sweep failed (as `sand sweep` exits 1): the results of the others are
    written, the failed tasks are in stats['errors'] (JSON lines), and a rerun retries them.
    .stats holds the counts sweep() would have returned."""

    def __init__(self, stats: Dict[str, Any]) -> None:
        where = stats.get("errors") or "stderr"
        super().__init__(f"{stats['failed']} collisions failed (see {where}); rerun the sweep to retry them")
        self.stats = stats


def need_file(path: PathLike, what: str) -> str:
    """The path as a str; raises MissingFileError if nothing is there."""
    p = _os.fspath(path)
    if not _os.path.exists(p):
        raise MissingFileError(p, what)
    return p
