"""Output files that are never seen half-written: the one atomic writer every command uses.

A file is written under a temporary name beside its final one (``.NAME.partial-PID.N``) and put
in place only when finished. Without ``force`` it is linked into place (``os.link`` fails if
the name appeared meanwhile, so two writers racing for one name cannot both win); with
``force`` it replaces a regular file, never a directory, device, FIFO or symlink. A process
that dies leaves its ``.partial-PID`` file behind: ``remove_stale_partials`` clears those whose
process is gone.
"""

from __future__ import annotations

import contextlib
import errno
import itertools
import os
import re
import stat
from pathlib import Path
from types import TracebackType
from typing import IO, Any

from .errors import MovplanError


class FileError(MovplanError, OSError):
    """An output file that cannot be written, or must not be replaced; names the path."""

    def __init__(self, path: Path | str, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"{path}: {reason}")


_PARTIAL = re.compile(r"^\.(?P<name>.+)\.partial-(?P<pid>\d+)(\.\d+)?$")
#: writers of one process to one name get apart temporary names
_SERIAL = itertools.count()


def check_target(path: Path, force: bool) -> None:
    """Refuse a target that exists (unless ``force``) or that is not a regular file."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise FileError(path, f"cannot write: {exc.strerror}") from None
    if stat.S_ISDIR(st.st_mode):
        raise FileError(path, "is a directory")
    if not stat.S_ISREG(st.st_mode):
        raise FileError(path, "exists and is not a regular file; not replaced")
    if not force:
        raise FileError(path, "exists; pass --force to overwrite it")


def _describe(exc: OSError) -> str:
    if exc.errno == errno.ENOSPC:
        return "cannot write: no space left on device"
    return f"cannot write: {exc.strerror or exc}"


class AtomicFile:
    """A file written under ``tmp`` and put at ``path`` by ``commit`` (``discard`` drops it).

    ``open`` gives a file object on ``tmp``; a writer that writes the file itself (rerun's
    ``save``) may write to ``tmp`` directly. A context manager: commits on success, discards on
    an exception.
    """

    def __init__(self, path: str | Path, *, force: bool = False) -> None:
        self.path = Path(path)
        self.force = force
        check_target(self.path, force)
        if not self.path.parent.is_dir():
            raise FileError(self.path, "cannot write: its folder does not exist")
        self.tmp = self.path.with_name(f".{self.path.name}.partial-{os.getpid()}.{next(_SERIAL)}")
        self._file: IO[Any] | None = None
        self.done = False

    def open(self, mode: str = "wb") -> IO[Any]:
        try:
            fd = os.open(self.tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            text = "b" not in mode
            self._file = (
                os.fdopen(fd, mode, encoding="utf-8", newline="") if text else os.fdopen(fd, mode)
            )
        except OSError as exc:
            raise FileError(self.path, _describe(exc)) from None
        return self._file

    def write(self, data: bytes | str) -> None:
        f = self.open("w" if isinstance(data, str) else "wb")
        try:
            f.write(data)
        except OSError as exc:
            self.discard()
            raise FileError(self.path, _describe(exc)) from None

    def commit(self) -> Path:
        """Flush, sync and put the file at its name; on any failure nothing is at the name
        that was not there before."""
        if self.done:
            return self.path
        try:
            if self._file is not None:
                self._file.flush()
                os.fsync(self._file.fileno())
                self._file.close()
                self._file = None
            self._place()
        except OSError as exc:
            self.discard()
            if isinstance(exc, FileError):
                raise
            raise FileError(self.path, _describe(exc)) from None
        self.done = True
        return self.path

    def _place(self) -> None:
        if self.force:
            check_target(self.path, True)
            os.replace(self.tmp, self.path)
            return
        try:
            os.link(self.tmp, self.path)
        except FileExistsError:
            raise FileError(self.path, "appeared while writing; not overwritten") from None
        except OSError as exc:
            if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EXDEV, errno.EOPNOTSUPP):
                raise
            # a filesystem without hard links: the check and the rename are not one step
            check_target(self.path, False)
            os.replace(self.tmp, self.path)
            return
        self.tmp.unlink()

    def discard(self) -> None:
        if self.done:
            return
        self.done = True
        if self._file is not None:
            with contextlib.suppress(OSError):
                self._file.close()
            self._file = None
        with contextlib.suppress(OSError):
            self.tmp.unlink()

    def __enter__(self) -> AtomicFile:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


def write_atomic(path: str | Path, data: bytes | str, *, force: bool = False) -> Path:
    """Write ``data`` to ``path`` whole or not at all."""
    out = AtomicFile(path, force=force)
    out.write(data)
    return out.commit()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_partials(folder: str | Path) -> list[Path]:
    """Remove the ``.NAME.partial-PID`` files in ``folder`` whose process is gone; return
    them. Files of live processes (another run writing now) are left alone."""
    removed = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return []
    for entry in entries:
        m = _PARTIAL.match(entry.name)
        if m and entry.is_file(follow_symlinks=False) and not _alive(int(m["pid"])):
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed
