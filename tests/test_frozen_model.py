"""A loaded project is read-only in fact: every mutation the model once allowed is refused (a field
assigned, a list appended to or cleared, a map written), all the way down; the runtime's copies stay
writable."""
from __future__ import annotations

import dataclasses

import pytest

import nauscat

PROJECT = """<?xml version="1.0" ?>
<project name="frozen" width="16" height="8">
  <assets>
    <constants><constant name="K" value="2" /></constants>
    <scenes><scene name="S"><geometry name="g" type="SPHERE" material="m" /></scene></scenes>
    <cameras><camera name="C" /></cameras>
    <lights><light name="L" /></lights>
  </assets>
  <pipelines><pipeline name="p">
    <pass class="default" name="draw">
      <scenes><scene name="S" /></scenes>
      <camera name="C" />
      <lights><light name="L" /></lights>
    </pass>
  </pipeline></pipelines>
</project>
"""


@pytest.fixture
def project(tmp_path):
    (tmp_path / "p.xml").write_text(PROJECT)
    return nauscat.load(str(tmp_path / "p.xml"))


def mutations(project):
    """Each mutation the issue names, and a few more of the same kinds, as (what, callable)."""
    p = project.pipeline.passes[0]
    material = next(mat for lib in project.libraries.values() for mat in lib.materials.values())
    return [
        ("project.width =", lambda: setattr(project, "width", 64)),
        ("pipelines.append", lambda: project.pipelines.append(project.pipeline)),
        ("constants[k] =", lambda: project.constants.__setitem__("K", 3.0)),
        ("libraries[k] =", lambda: project.libraries.__setitem__("X", None)),
        ("pass.scenes.append", lambda: p.scenes.append("S")),
        ("material.textures.clear()", lambda: material.textures.clear()),
        ("pass.values[k] =", lambda: p.values.__setitem__("INSTANCE_COUNT", 2)),
        ("pass.values =", lambda: setattr(p, "values", {})),
        ("pass.camera =", lambda: setattr(p, "camera", None)),
        ("camera.values[k] =", lambda: project.cameras["C"].values.__setitem__("FOV", 10.0)),
        ("scene.geometries.pop()", lambda: project.scenes["S"].geometries.pop()),
        ("material.color[k] =", lambda: material.color.__setitem__("DIFFUSE", (0, 0, 0, 1))),
        ("diagnostics.append", lambda: project.diagnostics.append(None)),
        ("del project.name", lambda: delattr(project, "name")),
    ]


def test_every_mutation_of_a_loaded_project_is_refused(project):
    for what, mutate in mutations(project):
        with pytest.raises((TypeError, AttributeError, dataclasses.FrozenInstanceError)):
            mutate()
            pytest.fail(f"{what} changed the loaded project")
    assert project.width == 16 and project.constants["K"] == 2.0 and len(project.pipelines) == 1


def test_the_message_says_why(project):
    with pytest.raises(dataclasses.FrozenInstanceError, match="a loaded project is read-only"):
        project.width = 64


@pytest.mark.gl
def test_the_runtime_changes_its_own_copies(project, runtime_factory):
    rt = runtime_factory(project)
    rt.cameras["C"].values["FOV"] = 10.0
    rt.pass_values["p#draw"]["INSTANCE_COUNT"] = 2
    rt.render()
    assert project.cameras["C"].values["FOV"] == 60.0 and project.pipeline.passes[0].values["INSTANCE_COUNT"] == 0
