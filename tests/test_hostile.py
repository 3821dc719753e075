"""Hostile or oversized input: refused clearly, before anything is allocated or written."""
from __future__ import annotations

import pytest

import nauscat
from nauscat.cli import main
from tests.conftest import REPO

DEMO = str(REPO / "projects" / "demo" / "earth.xml")


def test_targets_over_the_memory_limit_are_refused_before_allocation(gl_ctx, tmp_path, capsys):
    project = nauscat.load(DEMO, defines={"RT_WIDTH": 16384, "RT_HEIGHT": 16384})
    with pytest.raises(nauscat.LoadError, match=r"\d+ MiB, over the 2048 MiB limit.*nothing was allocated"):
        nauscat.Runtime(project, size=(64, 64), ctx=gl_ctx)
    with pytest.raises(nauscat.LoadError, match="over the 1 MiB limit"):
        nauscat.Runtime(nauscat.load(DEMO), size=(512, 512), ctx=gl_ctx, max_memory=1024 ** 2)
    out = tmp_path / "big.png"
    assert main(["render", DEMO, "--size", "16384x16384", "-o", str(out)]) == 2
    assert not out.exists() and not list(tmp_path.iterdir())  # nothing half-written
    assert "nothing was allocated" in capsys.readouterr().err
    assert gl_ctx.error == "GL_NO_ERROR"


def test_sizes_beyond_the_gl_limits_are_refused(gl_ctx):
    side = int(gl_ctx.info["GL_MAX_TEXTURE_SIZE"])
    with pytest.raises(nauscat.LoadError, match="beyond what this OpenGL allows|out of range"):
        nauscat.Runtime(nauscat.load(DEMO), size=(side + 1, 8), ctx=gl_ctx)
    assert main(["render", DEMO, "--size", "20000x20", "-o", "never.png"]) == 2  # argparse range check


def test_paths_leading_outside_the_project_folder(write_files, tmp_path):
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (outside / "secret.frag").write_text("#version 330\nout vec4 c; void main() { c = vec4(1); }\n")
    root = write_files({
        "proj/p.xml": """
            <?xml version="1.0" ?>
            <project name="p">
              <assets><materialLibs><materialLib filename="lib.mlib"/></materialLibs></assets>
              <pipelines><pipeline name="p"><pass class="quad" name="q"><material name="m" fromLibrary="L"/></pass>
              </pipeline></pipelines>
            </project>""",
        "proj/lib.mlib": """
            <?xml version="1.0" ?>
            <materialLib name="L">
              <shaders><shader name="s" vs="q.vert" ps="../elsewhere/secret.frag" /></shaders>
              <materials><material name="m"><shader name="s" /></material></materials>
            </materialLib>""",
        "proj/q.vert": "#version 330\nin vec4 position; void main() { gl_Position = position; }\n"})
    path = str(root / "proj" / "p.xml")
    line3 = (root / "proj" / "lib.mlib").read_text().splitlines()[2]
    for mode in ({}, {"lenient": True}, {"strict": True}):  # an error in every mode (issue 25)
        with pytest.raises(nauscat.LoadError, match="outside the project's folder") as info:
            nauscat.load(path, **mode)
        (error,) = [d for d in info.value.errors if "outside the project's folder" in d.message]
        assert str(error.location).endswith(f"lib.mlib:3:{line3.index('ps=') + 1}")
        assert "secret.frag" in error.message
    assert nauscat.load(path, allow_outside=[str(outside)]).warnings == []
    (tmp_path / ".nauscat-root").write_text("")  # a marker makes the whole tree one project
    assert not [w for w in nauscat.load(path).warnings if "outside" in w.message]
