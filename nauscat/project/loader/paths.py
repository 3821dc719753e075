"""Where a project's files are: the project's folder (the `.nauscat-root` rule) and Nau3D's paths
(Windows separators, case-insensitive names as on the Windows machines the projects were made on)."""
from __future__ import annotations

import os

ROOT_MARKER = ".nauscat-root"


def project_root(project_dir: str) -> str:
    """The project's folder: its file's folder, or the nearest parent holding a `.nauscat-root`
    file (a tree of scenes sharing shaders, like this repository)."""
    here = os.path.realpath(project_dir)
    folder = here
    while True:
        if os.path.exists(os.path.join(folder, ROOT_MARKER)):
            return folder
        parent = os.path.dirname(folder)
        if parent == folder:
            return here
        folder = parent


def resolve_path(base_dir: str, rel: str) -> tuple[str, bool]:
    """Join a Nau path (maybe with Windows '\\') to its base; fall back to a case-insensitive match,
    since Nau3D projects were written on Windows. Returns (path, exists)."""
    rel = rel.replace("\\", "/")
    path = os.path.normpath(os.path.join(base_dir, rel))
    if os.path.exists(path):
        return path, True
    current = os.path.normpath(base_dir) if not os.path.isabs(rel) else os.sep
    for part in rel.split("/"):
        if part in ("", "."):
            continue
        if part == "..":
            current = os.path.dirname(current)
            continue
        candidate = os.path.join(current, part)
        if not os.path.exists(candidate):
            try:
                matches = [e for e in os.listdir(current) if e.lower() == part.lower()]
            except OSError:
                return path, False
            if not matches:
                return path, False
            candidate = os.path.join(current, matches[0])
        current = candidate
    return current, True


# what Nau3D itself does with a file it cannot open: ProjectLoader throws, and its GLUT demo prints the
# message and exits (nauGlut.cpp); said in every message about a file nauscat finds and Nau3D does not
NAU3D_STOPS = "Nau3D stops loading the project here and exits ('... does not exist'); with --lenient nauscat goes on"


def exact_path_exists(base_dir: str, rel: str) -> bool:
    """Whether the name, as written (with '/' separators), names an existing file or folder: what
    Nau3D finds on a case-sensitive file system, without resolve_path's case-insensitive fallback."""
    return os.path.exists(os.path.normpath(os.path.join(base_dir, rel.replace("\\", "/"))))


def inside(root: str, path: str) -> bool:
    """Whether `path` (resolved, links followed) lies in the folder `root`."""
    real = os.path.realpath(path)
    return os.path.commonpath([root, real]) == root


def split_pipeline(source: str) -> tuple[str, str | None]:
    """'PROJECT.xml#PIPELINE' -> (path, pipeline); anything else -> (source, None)."""
    path, sep, pipeline = str(source).rpartition("#")
    if sep and path.lower().endswith(".xml"):
        return path, pipeline or None
    return str(source), None
