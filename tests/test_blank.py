"""No blank successes (issue 23): a scene whose every model was skipped, or a pass that draws nothing
because of it, is a located error, not an exit-0 image of the clear colour. Real loads and renders."""
from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

import nauscat
from nauscat.errors import LoadError

PROJECT = """<?xml version="1.0"?>
<project name="B" width="16" height="16">
 <assets>
  <scenes><scene name="S">
   {scene}
  </scene></scenes>
  <cameras><camera name="C"><POSITION x="0" y="0" z="5"/><VIEW x="0" y="0" z="-1"/></camera></cameras>
 </assets>
 <pipelines><pipeline name="p"><pass class="default" name="draw">
  <scenes><scene name="S"/></scenes><camera name="C"/>
 </pass></pipeline></pipelines>
</project>"""


def project(write_files, scene: str, files: dict[str, str] | None = None) -> Path:
    root = write_files({"p.xml": PROJECT.format(scene=scene), **(files or {})})
    return root / "p.xml"


def errors_of(path: Path, **kw):
    with pytest.raises(LoadError) as info:
        nauscat.load(str(path), **kw)
    return info.value.errors


def line_of(path: Path, needle: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if needle in line)


def test_a_folder_of_no_model_nauscat_reads_is_an_error_at_the_folder_and_the_scene(write_files):
    path = project(write_files, '<folder name="models"/>', {"models/terrain.cbo": "CBO", "models/notes.txt": "x"})
    errors = errors_of(path)
    folder, scene = errors
    assert "holds no model nauscat reads: its 2 file(s) (e.g. 'notes.txt') are skipped" in folder.message
    assert folder.location.line_col[0] == line_of(path, "<folder")
    assert scene.message == "scene 'S' has nothing to draw: every model it names was skipped ('models')"
    assert scene.location.line_col[0] == line_of(path, '<scene name="S">')


def test_lenient_warns_at_load_and_the_pass_is_refused_when_it_runs(write_files, runtime_factory):
    path = project(write_files, '<folder name="models"/>', {"models/terrain.cbo": "CBO"})
    loaded = nauscat.load(str(path), lenient=True)
    warned = [d.message for d in loaded.warnings]
    assert any("holds no model nauscat reads" in w for w in warned)
    assert any("scene 'S' has nothing to draw" in w for w in warned)
    with pytest.raises(LoadError) as info:
        runtime_factory(loaded, size=(8, 8)).render(1)
    (d,) = info.value.diagnostics
    assert "pass 'p#draw' has nothing to draw" in d.message and "(models)" in d.message
    assert d.location.line_col[0] == line_of(path, "<folder")


def test_a_missing_model_alone_empties_the_scene(write_files):
    path = project(write_files, '<file name="gone.obj"/>')
    messages = [d.message for d in errors_of(path)]
    assert any("model file not found: 'gone.obj'" in m for m in messages)
    assert "scene 'S' has nothing to draw: every model it names was skipped ('gone.obj')" in messages


def test_a_missing_model_beside_geometry_is_not_an_empty_scene(write_files, runtime_factory):
    path = project(write_files, '<file name="gone.obj"/><geometry name="b" type="BOX"/>')
    loaded = nauscat.load(str(path), lenient=True)
    assert not any("has nothing to draw" in d.message for d in loaded.warnings)
    img = runtime_factory(loaded, size=(8, 8)).render(1).read()
    assert len({tuple(px) for px in img.reshape(-1, img.shape[-1])}) > 1  # the box is drawn


def nbo_of_nothing() -> bytes:
    """An .nbo with one object and no renderable (NULLOBJECT): read, but nothing to draw."""
    def s(t: str) -> bytes:
        return struct.pack("<I", len(t)) + t.encode() + b"\0"
    return struct.pack("<I", 0) + s("OctreeUnified") + struct.pack("<I", 1) + s("SimpleObject") + s("o") + \
        s("BoundingBox") + struct.pack("<I", 0) + struct.pack("<16f", *[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]) + \
        s("NULLOBJECT")


def test_models_that_hold_no_triangles_are_refused_when_drawn(write_files, runtime_factory):
    path = project(write_files, '<file name="empty.nbo"/>')
    (path.parent / "empty.nbo").write_bytes(nbo_of_nothing())
    loaded = nauscat.load(str(path))  # the file is there and in a format nauscat reads
    with pytest.raises(LoadError) as info:
        runtime_factory(loaded, size=(8, 8)).render(1)
    (d,) = info.value.diagnostics
    assert "pass 'p#draw' has nothing to draw: its scenes' model file(s) (empty.nbo) hold no triangles" in d.message
    assert d.location.line_col[0] == line_of(path, "empty.nbo")


def test_the_cli_exits_2_with_the_located_reason(write_files, tmp_path):
    path = project(write_files, '<folder name="models"/>', {"models/terrain.cbo": "CBO"})
    r = subprocess.run([sys.executable, "-m", "nauscat", "render", str(path), "-o", str(tmp_path / "o.png"),
                        "--size", "8x8", "--lenient"], capture_output=True, text=True, timeout=120,
                       env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])})
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert f"p.xml:{line_of(path, '<folder')}:" in r.stderr and "has nothing to draw" in r.stderr
    assert not (tmp_path / "o.png").exists()
