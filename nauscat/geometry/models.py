"""One entry point for every model file a scene names: the reader its name calls for (formats.py),
its bytes read through the caller's `read(path, what)` (the project's access rule), `SWAP_YZ` where
Nau3D applies it (Assimp models), and a located error naming the reader's reason when it fails."""
from __future__ import annotations

import importlib
from typing import Callable

from ..errors import Diagnostic, LoadError, Location
from .formats import REFUSED_FORMATS, SUPPORTED_FORMATS, model_extension, reader_of
from .mesh import Mesh, MtlMaterial


def load_model(path: str, read: Callable[[str, str], bytes], swap_yz: bool = False,
               warnings: list[str] | None = None, quotable: bool | Callable[[str], bool] = True,
               room: Callable[[int, str], None] | None = None) -> tuple[list[Mesh], dict[str, MtlMaterial]]:
    """(meshes, materials by name) of the model file `path`. `read(path, what)` returns a file's
    bytes (what: "model", "OBJ" or "MTL"); `room(nbytes, what)` raises when arrays of that size do
    not fit the memory left; `quotable(path)` (or a bool for every file) says whether a message may
    quote a file (those inside the project's folder may)."""
    may_quote = quotable if callable(quotable) else (lambda _p, q=bool(quotable): q)
    try:
        return _load(path, read, swap_yz, warnings, may_quote(path), room)
    except LoadError as exc:
        # a file outside the project's folder: where the reader stopped, never what the file holds there
        first = exc.diagnostics[0]
        where = first.location.path if first.location is not None else None
        if where is None or may_quote(where) or "is not shown" in first.message:
            raise
        raise LoadError(f"model {path} cannot be read; the reason is not shown for a file outside the project's "
                        "folder (pass --allow-outside FOLDER to see it)", first.location) from None


def _load(path, read, swap_yz, warnings, quotable, room):
    kind = reader_of(path)
    if kind is None:
        ext = model_extension(path)
        why = REFUSED_FORMATS.get(ext, "an unknown format")
        raise LoadError(f"model {path}: '{ext or 'no extension'}' is {why}; nauscat reads: "
                        f"{', '.join(SUPPORTED_FORMATS)}", Location(path_override=path))
    reader = importlib.import_module(f"{__package__}.{kind}")  # imported when a model needs it
    if swap_yz and not reader.SWAPS_YZ and warnings is not None:
        warnings.append(str(Diagnostic("warning", f"SWAP_YZ has no effect on {reader.KIND} (Nau3D applies it in "
                                       "its Assimp loader only)", Location(path_override=path))))
    return reader.read_model(path, read, swap_yz, warnings, quotable, room)
