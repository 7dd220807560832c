"""A missing input file raises FileNotFoundError, as Python's own open() does; the error is also
a sand.Error (a ValueError), so code that caught that before still does."""
import errno as _errno
import os as _os

from ._sand import Error


class MissingFileError(Error, FileNotFoundError):
    """An input file that does not exist (errno ENOENT, filename set)."""

    def __init__(self, path, what):
        msg = f"{what} '{path}': no such file"
        Error.__init__(self, msg)
        self.errno = _errno.ENOENT
        self.strerror = msg
        self.filename = path

    def __str__(self):
        return self.strerror


def need_file(path, what):
    """The path as a str; raises MissingFileError if nothing is there."""
    p = _os.fspath(path)
    if not _os.path.exists(p):
        raise MissingFileError(p, what)
    return p
