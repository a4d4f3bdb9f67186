"""Atomic file output: a crash or an interrupt never leaves a file that looks complete."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator


def _ordinary_file_mode() -> int:
    # os.umask can only be read by setting it; done once at import (while the process is still
    # single-threaded), not per write, so no other thread ever creates a file under umask 0.
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


FILE_MODE = _ordinary_file_mode()


@contextlib.contextmanager
def atomic_path(path: str | Path, *, create: bool = True, fsync: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it into place only on success, with the
    permissions an ordinary new file gets (mkstemp's are private to the user).

    ``create=False``: the temporary name does not exist yet, for writers that must create the
    file themselves. ``fsync``: the file's data, then the folder's entry, reach the disk before
    the call returns, so a power cut cannot leave the name on an empty file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    if not create:
        tmp.unlink()
    try:
        yield tmp
        if fsync:
            with open(tmp, "rb+") as f:
                os.fsync(f.fileno())
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
        if fsync:
            dir_fd = os.open(path.parent, os.O_RDONLY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)
    finally:
        if tmp.exists():
            tmp.unlink()


def atomic_write_text(path: str | Path, text: str, *, fsync: bool = False) -> None:
    with atomic_path(path, fsync=fsync) as tmp:
        tmp.write_text(text)


def save_figure(fig, path: str | Path) -> Path:
    """A matplotlib figure as a PNG at ``path``, atomically."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    return Path(path)
