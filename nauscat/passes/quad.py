"""Class `quad`: one full-screen quad (positions ±1 at z = −1, texCoord0 0..1, identity matrices),
drawn with `__Quad` showing the pass's `<texture>`, or with its `<material>` or a materialMap from
`__Quad` (nau3d-format.md §4.9)."""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..errors import LoadError
from ..geometry import Mesh
from ..project import model as m
from .base import PassClass, material_io, material_textures

QUAD_MATERIAL = f"{m.DEFAULT_LIB}::__Quad"


@dataclass
class QuadData(m.Model):
    """A quad pass's own fields (`Pass.data`)."""

    texture: str | None = None  # the texture the full-screen quad shows
    material: str | None = None  # the material drawn instead of __Quad


@functools.cache
def the_quad() -> Mesh:
    """The one quad mesh every quad pass draws (so one VAO per program)."""
    return quad_mesh()


def quad_mesh() -> Mesh:
    pos = np.array([[-1, -1, -1, 1], [1, -1, -1, 1], [1, 1, -1, 1], [-1, 1, -1, 1]], dtype="f4")
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype="f4")
    normal = np.tile(np.array([0, 0, 1], dtype="f4"), (4, 1))
    return Mesh("__Quad", "__Quad", "TRIANGLES", {"position": pos, "texCoord0": uv, "normal": normal},
                np.array([0, 1, 2, 0, 2, 3], dtype="u4"))


class QuadPass(PassClass):
    name = "quad"
    own_tags = {"texture": "tag_texture", "material": "tag_material"}

    def new_data(self) -> QuadData:
        return QuadData()

    @staticmethod
    def tag_texture(ctx, node, p: m.Pass) -> None:
        ctx.check_attrs(node, required=("name",), allowed=("fromLibrary",))
        if node.get("name"):
            p.data.texture = ctx.refer("texture", ctx.qualify(node.get("name"), node.get("fromLibrary"), None),
                                       node.loc)

    @staticmethod
    def tag_material(ctx, node, p: m.Pass) -> None:
        ctx.check_attrs(node, required=("name", "fromLibrary"))
        if node.get("name"):
            p.data.material = ctx.refer("material", ctx.qualify(node.get("name"), node.get("fromLibrary"), None),
                                        node.loc)

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        if p.data.texture and p.data.material:
            ctx.err(f"quad pass '{p.full_name}' has both <texture> and <material>: give one", p.loc)
        if p.camera:
            ctx.refer("camera", p.camera, p.loc, owner=f"pass '{p.full_name}' uses")

    def reads(self, project: m.Project, p: m.Pass) -> list[str]:
        reads = [p.data.texture] if p.data.texture else []
        reads += material_textures(project, p.data.material) + material_io(project, p.data.material)[0]
        return reads + super().reads(project, p)

    def data_writes(self, project: m.Project, p: m.Pass) -> list[str]:
        return list(dict.fromkeys(material_io(project, p.data.material)[1] + super().data_writes(project, p)))

    def sources(self, ctx, run, maps: list[m.MaterialMap]) -> list[tuple]:
        return [(ctx.item(the_quad(), "__Quad"), self.material(ctx, run.pass_, maps))]

    @staticmethod
    def material(ctx, p: m.Pass, maps: list[m.MaterialMap]) -> m.MaterialDef:
        for mp in reversed(maps):
            if mp.matches("__Quad"):
                return ctx.material(mp.to_material)
        if p.data.material:
            return ctx.material(p.data.material)
        if not p.data.texture:
            raise LoadError(f"quad pass '{p.full_name}' has no <texture>, <material> or materialMap from '__Quad': "
                            "it has nothing to draw", p.loc)
        return textured_quad(ctx, p, p.data.texture)


def textured_quad(ctx, p: m.Pass, texture: str) -> m.MaterialDef:
    """`__Quad` showing `texture` in unit 0, as a quad pass's <texture> asks (the runtime's own material)."""
    def make() -> m.MaterialDef:
        mat = ctx.material(QUAD_MATERIAL).clone(f"{p.full_name}::__Quad")
        mat.textures = [m.TextureBinding(0, texture, {}, p.loc)]
        return mat

    return ctx.own_material(f"{p.full_name}::__Quad", make)
