"""Atomic file writes: a temporary file in the same folder, renamed into place, so an interrupted
run never leaves a half-written PNG, .npy or report behind."""
from __future__ import annotations

import os
import tempfile
from typing import BinaryIO, Callable

from .errors import NauscatError


def atomic_write(path: str, write: Callable[[BinaryIO], object]) -> None:
    folder = os.path.dirname(os.path.abspath(path)) or "."
    if not os.path.isdir(folder):
        raise NauscatError(f"cannot write {path}: folder {folder} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=".nauscat-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; a PNG should be as readable as any file
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_png(path: str, image) -> None:
    from PIL import Image

    atomic_write(path, lambda fh: Image.fromarray(image).save(fh, format="PNG"))


def write_text(path: str, text: str) -> None:
    atomic_write(path, lambda fh: fh.write(text.encode("utf-8")))
