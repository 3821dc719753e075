"""A pass class is one module and one registration line: this file alone adds the class `tint` (its
own tag, its own parsed fields, its own PASS attribute, its reads and writes, its execution through
the PassContext) and renders a project that uses it."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

import nauscat
from nauscat.geometry import Mesh
from nauscat.passes.base import PassClass, material_io, material_textures
from nauscat.project import classes
from nauscat.project import model as m


@dataclass
class TintData:
    material: str | None = None  # the material drawn over the left half of the output


def left_half() -> Mesh:
    pos = np.array([[-1, -1, 0, 1], [0, -1, 0, 1], [0, 1, 0, 1], [-1, 1, 0, 1]], dtype="f4")
    return Mesh("half", "half", "TRIANGLES", {"position": pos}, np.array([0, 1, 2, 0, 2, 3], dtype="u4"))


class TintPass(PassClass):
    """Draws its own mesh (the left half of clip space) with the material of its <shade> tag; the
    shader reads the class's own PASS attribute TINT."""

    name = "tint"
    own_tags = {"shade": "tag_shade"}
    mesh = left_half()

    def declare(self, attrs) -> None:
        attrs.add("TINT", "VEC4", (1.0, 0.0, 1.0, 1.0))

    def new_data(self) -> TintData:
        return TintData()

    @staticmethod
    def tag_shade(ctx, node, p: m.Pass) -> None:
        ctx.check_attrs(node, required=("material", "fromLibrary"))
        p.data.material = ctx.refer("material", ctx.qualify(node.get("material"), node.get("fromLibrary"), None),
                                    node.loc)

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        if not p.data.material:
            ctx.err(f"tint pass '{p.full_name}' needs a <shade material= fromLibrary=/>", p.loc)

    def reads(self, project: m.Project, p: m.Pass) -> list[str]:
        return material_textures(project, p.data.material) + material_io(project, p.data.material)[0]

    def sources(self, ctx, run, maps) -> list[tuple]:
        return [(ctx.item(self.mesh, "half"), ctx.material(run.pass_.data.material))]

    def execute(self, ctx, run) -> None:
        ctx.draw(run)


@pytest.fixture
def tint_class():
    classes.register("tint", TintPass())  # the one registration line
    yield
    classes.unregister("tint")


MLIB = """<?xml version="1.0" ?>
<materialLib name="T">
  <shaders><shader name="tint" vs="tint.vert" ps="tint.frag" /></shaders>
  <materials>
    <material name="tint"><shader name="tint"><values>
      <valueof uniform="tint" type="PASS" context="CURRENT" component="TINT" />
    </values></shader></material>
  </materials>
</materialLib>
"""
PROJECT = """<?xml version="1.0" ?>
<project name="toy" width="8" height="8">
  <assets><materialLibs><materialLib filename="t.mlib"/></materialLibs></assets>
  <pipelines><pipeline name="p">
    <pass class="tint" name="left">
      <TINT x="0.2" y="0.6" z="1.0" w="1.0" />
      <shade material="tint" fromLibrary="T" />
    </pass>
  </pipeline></pipelines>
</project>
"""
SHADERS = {"tint.vert": "#version 330\nin vec4 position;\nvoid main() { gl_Position = position; }\n",
           "tint.frag": "#version 330\nuniform vec4 tint;\nout vec4 colour;\nvoid main() { colour = tint; }\n"}


@pytest.mark.gl
def test_a_pass_class_from_a_test_file_renders(tmp_path, tint_class, runtime_factory):
    for name, text in {"p.xml": PROJECT, "t.mlib": MLIB, **SHADERS}.items():
        (tmp_path / name).write_text(text)
    project = nauscat.load(str(tmp_path / "p.xml"))
    p = project.pipeline.passes[0]
    assert (p.pass_class, p.data.material, p.values["TINT"]) == ("tint", "T::tint", (0.2, 0.6, 1.0, 1.0))
    image = runtime_factory(project).render().read()
    # the left half is the tint in 8 bits (0.2 and 0.6 are 51 and 153 of 255 exactly), the right half
    # the output's clear colour
    assert (image[:, :4] == (51, 153, 255, 255)).all()
    assert (image[:, 4:] == 0).all()


def test_the_class_schema_is_checked(tmp_path, tint_class):
    (tmp_path / "t.mlib").write_text(MLIB)
    (tmp_path / "p.xml").write_text(PROJECT.replace('<shade material="tint" fromLibrary="T" />', ""))
    with pytest.raises(nauscat.LoadError, match="tint pass 'p#left' needs a <shade material= fromLibrary=/>"):
        nauscat.load(str(tmp_path / "p.xml"))


def test_unregistered_the_class_is_unknown(tmp_path):
    (tmp_path / "t.mlib").write_text(MLIB)
    (tmp_path / "p.xml").write_text(PROJECT)
    with pytest.raises(nauscat.LoadError, match="pass class 'tint' is unknown"):
        nauscat.load(str(tmp_path / "p.xml"))
