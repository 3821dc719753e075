"""The real Nau3D corpus (shared/nau3d-projects, read in place): every file is readable, every project
either loads leniently or is refused with located errors that say why; never another exception.

Run with `pytest -s tests/test_corpus.py` to see the counts."""
from __future__ import annotations

import collections
import os
import re
from functools import lru_cache
from pathlib import Path

import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.project.loader import resolve_path
from nauscat.project.xmlread import read_bytes, read_file


def _corpus() -> Path | None:
    env = os.environ.get("NAUSCAT_CORPUS")
    path = Path(env) if env else Path(__file__).resolve().parents[1].parent / "shared" / "nau3d-projects"
    return path if path.is_dir() else None


CORPUS = _corpus()
MODELS = CORPUS.parent / "models" if CORPUS else None  # Nau3D's models/, beside the projects as in its repository
pytestmark = [pytest.mark.corpus, pytest.mark.skipif(CORPUS is None, reason="the Nau3D corpus is not available: expected "
                                                       "../shared/nau3d-projects next to the repository, or a "
                                                       "folder named by $NAUSCAT_CORPUS")]

# Counts observed when these tests were written; raise them as nauscat learns more, never lower them.
MIN_PROJECTS = 95
MIN_LOADED = 44  # 42, then compute passes, image textures and buffers (branch compute)
MIN_LIBRARIES = 66
MIN_XML_FILES = 165  # .xml + .mlib + .plib

# Every error message in a refusal must say which feature is unsupported, or which check failed.
# (reason label, pattern); the label may use the pattern's first group.
UNSUPPORTED = [
    ("pass class {0}", r"of class '([\w]+)' cannot run"),
    ("model format {0}", r"is a format nauscat does not read \('(\.\w+)'\)"),
    ("model format {0} (unknown)", r"is an unknown format \('([^']*)'\)"),
    ("physics libraries", r"physics libraries"),
    ("<buffers> scenes", r"<buffers> scenes \(geometry from buffers\) are not supported"),
    ("bindless textures", r"CREATE_BUFFER makes a buffer of bindless texture handles"),
    ("legacy <color clear=>", r"<color clear=\.\.> is the old pass syntax"),
    ("valueof type {0}", r"valueof type '(\w+)' is not an object type"),
    ("texture arrays", r"is made by <arrayOfTextures name="),
]
# consequences of something unsupported (or genuine mistakes in the corpus files)
CONSEQUENCES = [
    ("pipeline without usable pass", r"pipeline '.*' has no usable <pass>"),
    ("pass without scenes", r"pass '.*' draws no scenes"),
    ("pass without camera", r"pass '.*' needs a <camera name=\.\./>"),
    ("undefined camera", r"uses camera '.*', which is not defined"),
    ("undefined scene", r"draws scene '.*', which is not defined"),
    ("undefined texture", r"texture '.*' is neither a texture nor a render-target attachment"),
    ("undefined buffer", r"buffer '.*' is not defined"),  # e.g. one a physics plugin would make
    ("value out of range", r"value .* is out of range"),
]


def classify(message: str) -> tuple[str, bool] | None:
    """(reason, is_unsupported_feature) or None when the message is of no known kind."""
    for label, pattern in UNSUPPORTED:
        m = re.search(pattern, message)
        if m:
            return label.format(*m.groups()), True
    for label, pattern in CONSEQUENCES:
        if re.search(pattern, message):
            return label, False
    return None


def rel(path) -> str:
    return os.path.relpath(str(path), str(CORPUS))


@lru_cache(maxsize=None)
def corpus_files(suffixes: tuple[str, ...]) -> tuple[Path, ...]:
    return tuple(sorted(p for p in CORPUS.rglob("*") if p.is_file() and p.suffix.lower() in suffixes))


@lru_cache(maxsize=None)
def lenient_results():
    """path -> Project or LoadError, for every project file; other exceptions propagate."""
    results = {}
    for path in corpus_files((".xml",)):
        try:
            # the corpus's models live beside it, in ../models (Nau3D's layout): allowed, as a user would
            results[path] = nauscat.load(str(path), lenient=True, allow_outside=[str(MODELS)] if MODELS else ())
        except LoadError as exc:
            results[path] = exc
    return results


def check_located(exc: LoadError, where: Path) -> None:
    assert exc.errors, f"{rel(where)}: LoadError without errors"
    for d in exc.errors:
        assert d.location is not None, f"{rel(where)}: error without a location: {d}"
        line, col = d.location.line_col
        assert line >= 1 and col >= 1, f"{rel(where)}: error without a line: {d}"
        assert os.path.isfile(d.location.path), f"{rel(where)}: location names no file: {d}"
        assert re.match(r"^.+:\d+:\d+: error: ", str(d)), str(d)


# ---------------------------------------------------------------------------------------- reading

def test_every_corpus_file_is_readable_by_the_tolerant_reader():
    files = corpus_files((".xml", ".mlib", ".plib"))
    assert len(files) >= MIN_XML_FILES
    roots = collections.Counter()
    for path in files:
        raw = path.read_bytes()
        root = read_bytes(raw, str(path), force_tolerant=True)
        assert root.tag, path
        assert read_file(str(path)).same_as(root), path  # the default path agrees
        roots[root.tag.lower()] += 1
    print(f"\ncorpus files read: {len(files)}; root elements: {dict(roots)}")
    assert roots["project"] >= MIN_PROJECTS
    assert roots["materiallib"] >= MIN_LIBRARIES


# ---------------------------------------------------------------------------------------- projects

def test_every_project_loads_or_is_refused_with_located_reasons():
    results = lenient_results()
    assert len(results) >= MIN_PROJECTS
    loaded = [p for p, r in results.items() if not isinstance(r, LoadError)]
    refused = {p: r for p, r in results.items() if isinstance(r, LoadError)}
    by_reason: collections.Counter = collections.Counter()
    unknown = []
    for path, exc in refused.items():
        check_located(exc, path)
        reasons = set()
        for d in exc.errors:
            kind = classify(d.message)
            if kind is None:
                unknown.append(f"{rel(path)}: {d}")
                continue
            reasons.add(kind)
        primary = sorted(r for r, unsupported in reasons if unsupported) or sorted(r for r, _ in reasons)
        for r in primary:
            by_reason[r] += 1
    print(f"\nprojects: {len(results)}; loaded (lenient): {len(loaded)}; refused: {len(refused)}")
    for reason, n in by_reason.most_common():
        print(f"  refused for {reason}: {n}")
    assert not unknown, "errors of no known kind:\n" + "\n".join(unknown)
    assert len(loaded) >= MIN_LOADED, sorted(rel(p) for p in loaded)


def test_loaded_projects_are_consistent():
    for path, result in lenient_results().items():
        if isinstance(result, LoadError):
            continue
        project = result
        assert project.path == str(path)
        assert project.pipelines and project.active_pipeline in [p.name for p in project.pipelines]
        assert all(d.severity == "warning" for d in project.diagnostics)
        for w in project.warnings:
            assert w.location is None or w.location.line_col[0] >= 1, w
        assert DEFAULT in project.libraries


DEFAULT = "__nau_material_lib"


def test_known_projects_load_leniently():
    results = lenient_results()
    simple = results[CORPUS / "simple" / "simple.xml"]
    assert not isinstance(simple, LoadError), simple
    assert [p.name for p in simple.pipeline.passes] == ["pass1"]
    assert simple.cameras["MainCamera"]["FAR"] == 100.0
    # the model lives beside the corpus, in ../models (Nau3D's layout): outside the project's folder,
    # which without --allow-outside is an error located at the <file> tag, --lenient too ...
    with pytest.raises(LoadError) as info:
        nauscat.load(str(CORPUS / "simple" / "simple.xml"), lenient=True)
    outside = [d for d in info.value.errors if "leads outside the project's folder" in d.message]
    assert len(outside) == 1 and "al.obj" in outside[0].message
    line = outside[0].location.line_col[0]
    assert "al.obj" in (CORPUS / "simple" / "simple.xml").read_text().splitlines()[line - 1]
    # ... and with the models folder allowed, the project loads without --lenient and without a warning
    # about its files
    allowed = nauscat.load(str(CORPUS / "simple" / "simple.xml"), allow_outside=[str(MODELS)])
    assert not [w for w in allowed.warnings if "outside" in w.message or "not found" in w.message]
    assert [os.path.basename(f.path) for f in allowed.scenes["Al"].files] == ["al.obj"]


LIGHTING = sorted(p.name for p in (CORPUS / "lighting").glob("*.xml")) if CORPUS else []
# these two name Nau3D's Teapot.3ds (scene MySceneT, param UNITIZE SWAP_YZ), read through Assimp
LIGHTING_3DS = {"diffuseAmbientSpecularPerPixel.xml", "diffuseAmbientSpecularPerVertex.xml"}


@pytest.mark.parametrize("name", LIGHTING)
def test_each_lighting_project_loads_leniently(name):
    result = lenient_results()[CORPUS / "lighting" / name]
    assert not isinstance(result, LoadError), result.format()
    assert "Lighting" in result.libraries
    assert result.pipeline.passes
    if name in LIGHTING_3DS:
        teapot = result.scenes["MySceneT"]
        assert [os.path.basename(f.path) for f in teapot.files] == ["Teapot.3ds"]
        assert teapot.params == ("UNITIZE", "SWAP_YZ")
        assert not [w for w in result.warnings if "Teapot.3ds" in w.message and "format" in w.message]


def test_lighting_corpus_folder_is_complete():
    assert len(LIGHTING) >= 10


def test_shadow_testbench_loads_with_its_light_camera():
    """depthmap2 (Nau3D's plugin shadow pass) runs as nauscat's depthmap: the project loads, and its
    pass owns the light camera other passes bind (shadow#getShadowMap-LightCam)."""
    path = CORPUS / "shadows" / "testebench-shadows.xml"
    project = lenient_results()[path]
    assert not isinstance(project, LoadError), project.format()
    p = project.pipeline.passes[0]
    assert (p.name, p.pass_class) == ("getShadowMap", "depthmap2")
    assert p.camera == "shadow#getShadowMap-LightCam" and p.camera in project.cameras
    assert project.cameras[p.camera]["TYPE"] == "ORTHO"


# ---------------------------------------------------------------------------------------- libraries

def referenced_libraries() -> set[str]:
    refs = set()
    for path in corpus_files((".xml",)):
        root = read_file(str(path))
        for assets in root.findall("assets"):
            for section in assets.findall("materialLibs"):
                for lib in section.children:
                    if lib.get("filename"):
                        refs.add(os.path.normcase(resolve_path(str(path.parent), lib.get("filename"))[0]))
    return refs


def test_unreferenced_libraries_load_standalone():
    refs = referenced_libraries()
    libs = corpus_files((".mlib",))
    assert len(libs) >= MIN_LIBRARIES
    unreferenced = [p for p in libs if os.path.normcase(str(p)) not in refs]
    assert unreferenced, "expected at least nauSettings/nauSystem.mlib"
    ok = 0
    for path in unreferenced:
        try:
            nauscat.load_library(str(path), lenient=True)
            ok += 1
        except LoadError as exc:
            check_located(exc, path)
    print(f"\nlibraries: {len(libs)}; referenced by a project: {len(libs) - len(unreferenced)}; "
          f"unreferenced: {len(unreferenced)}, of which load standalone: {ok}")
    assert ok >= 1
    assert CORPUS / "nauSettings" / "nauSystem.mlib" in unreferenced


def test_every_library_loads_standalone_or_is_refused_with_locations():
    ok = 0
    for path in corpus_files((".mlib",)):
        try:
            lib = nauscat.load_library(str(path), lenient=True)
            # a library named like the built-in one is merged into it (Nau3D merges same-name libraries)
            assert lib.path == str(path) or lib.name == DEFAULT, (lib.name, lib.path)
            ok += 1
        except LoadError as exc:
            check_located(exc, path)
    print(f"\nlibraries loading standalone (lenient, no project constants): {ok}")
    assert ok >= 47
