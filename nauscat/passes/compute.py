"""Class `compute`: one dispatch of its material's compute shader (`cs=`), `<material name=
fromLibrary= dimX= [dimY=1] [dimZ=1]/>` work groups — or, per axis, the group count read as a uint
from a buffer at a byte offset (`bufferX="Lib::buf" offsetX=bytes`, Nau3D's PassCompute). The counts
are the pass attributes DIM_X, DIM_Y, DIM_Z: `<DIM_X value=/>` child tags, scripts (setAttr) and
PASS valueofs see and change the same values. The material's textures, image textures, buffers,
uniforms and uniform blocks are bound as for a draw; what the shader writes through images and
buffers is made visible to later passes by a memory barrier after the dispatch."""
from __future__ import annotations

import struct
from dataclasses import dataclass

from ..errors import LoadError, NauscatError
from ..project import model as m
from .base import PassClass, material_io, material_textures

AXES = ("X", "Y", "Z")
DIM_ATTRS = ("DIM_X", "DIM_Y", "DIM_Z")  # the pass attributes holding the group counts


@dataclass
class ComputeData(m.Model):
    """A compute pass's own fields (`Pass.data`)."""

    material: str | None = None  # qualified: the material whose compute shader runs
    # per axis, the buffer (qualified) and byte offset its group count is read from, or None
    dim_buffers: tuple = (None, None, None)


class ComputePass(PassClass):
    name = "compute"
    tags = ("mode", "preScript", "testScript", "postScript", "preProcess", "postProcess", "lights")
    own_tags = {"material": "tag_material"}

    def declare(self, attrs) -> None:
        for n in DIM_ATTRS:
            attrs.add(n, "UINT", 1)  # the work-group counts (PASS attributes: one set for every class)

    def new_data(self) -> ComputeData:
        return ComputeData()

    @staticmethod
    def tag_material(ctx, node, p: m.Pass) -> None:
        dims = tuple(f"dim{a}" for a in AXES)
        buffers = tuple(f"buffer{a}" for a in AXES)
        offsets = tuple(f"offset{a}" for a in AXES)
        ctx.check_attrs(node, required=("name", "fromLibrary"), allowed=dims + buffers + offsets)
        if node.get("name"):
            p.data.material = ctx.refer("material", ctx.qualify(node.get("name"), node.get("fromLibrary"), None), node.loc)
        from_buffer = []
        for attr, dim, buf, off in zip(DIM_ATTRS, dims, buffers, offsets):
            if dim in node.attrs and buf in node.attrs:
                ctx.err(f"give {dim}= or {buf}= (a group count read from a buffer), not both", node.attr_loc(buf))
            elif dim in node.attrs:
                count = ctx.number(node, dim, "uint")
                if count is not None:
                    p.values[attr] = count
                    p.explicit.append(attr)
            if buf in node.attrs and node.get(buf):
                offset = ctx.number(node, off, "uint", 0)
                if offset is not None and offset % 4:
                    ctx.err(f"{off}={offset} is not a multiple of 4: the group count is a uint", node.attr_loc(off))
                name = ctx.refer("buffer", ctx.qualify(node.get(buf), None, None), node.attr_loc(buf))
                from_buffer.append((name, offset or 0))
            else:
                if off in node.attrs:
                    ctx.warn(f"{off}= has no effect without {buf}=", node.attr_loc(off))
                from_buffer.append(None)
        p.data.dim_buffers = tuple(from_buffer)
        if "dimX" not in node.attrs and "bufferX" not in node.attrs:
            ctx.err("a compute pass's <material> needs dimX= (work groups along x) or bufferX= (read from a buffer)",
                    node.loc)

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        if not p.data.material:
            ctx.err(f"compute pass '{p.full_name}' needs a <material name= fromLibrary= dimX= [dimY=] [dimZ=]/>",
                    p.loc)
        if p.camera:
            ctx.refer("camera", p.camera, p.loc, owner=f"pass '{p.full_name}' uses")

    def validate(self, ctx, project: m.Project, p: m.Pass) -> None:
        mat = project.material(p.data.material) if p.data.material else None
        shader = project.shader(mat.shader) if mat is not None and mat.shader else None
        if mat is not None and (shader is None or "cs" not in shader.stages):
            what = f"shader '{mat.shader}' has no cs= stage" if shader else "it has no <shader>"
            ctx.err(f"compute pass '{p.full_name}' runs material '{p.data.material}', but {what}: a compute pass needs a "
                    "material whose shader is a compute shader (<shader name= cs=file/>)", p.loc)

    def reads(self, project: m.Project, p: m.Pass) -> list[str]:
        reads = material_textures(project, p.data.material) + material_io(project, p.data.material)[0]
        return reads + [b[0] for b in p.data.dim_buffers if b]

    def writes(self, project: m.Project, p: m.Pass) -> list[str]:
        return list(dict.fromkeys(material_io(project, p.data.material)[1]))

    def sources(self, ctx, run, maps) -> list[tuple]:
        return []  # nothing to draw: the pass dispatches

    def prepare(self, ctx, run) -> None:
        ctx.compute_job(run, run.pass_.data.material)  # compile the compute shader, bind its material

    def execute(self, ctx, run) -> None:
        """One dispatch: its material's program, uniforms, textures, images, buffers and blocks, then
        glDispatchCompute(DIM_X, DIM_Y, DIM_Z)."""
        material = run.pass_.data.material
        ctx.compute_job(run, material)
        ctx.dispatch(run, material, group_counts(ctx, run))


def group_counts(ctx, run) -> tuple[int, int, int]:
    """DIM_X, DIM_Y, DIM_Z of the pass (its runtime copy): read from their buffers first where the
    pass names one (bufferX= offsetX=), as Nau3D's PassCompute::prepare does."""
    p, values = run.pass_, run.values
    for attr, source in zip(DIM_ATTRS, p.data.dim_buffers):
        if source:
            name, offset = source
            try:
                values[attr] = struct.unpack("<I", ctx.read_buffer(name, offset, 4, p.loc))[0]
            except NauscatError as exc:
                if isinstance(exc, LoadError):
                    raise
                raise LoadError(f"compute pass '{p.full_name}': {attr} from {exc.diagnostics[0].message}",
                                p.loc) from None
    counts = tuple(int(values[a]) for a in DIM_ATTRS)
    for attr, count, limit in zip(DIM_ATTRS, counts, ctx.max_work_groups):
        if count > limit:
            raise LoadError(f"compute pass '{p.full_name}': {attr} = {count} work groups, more than this "
                            f"OpenGL allows ({limit})", p.loc)
    if not all(counts) and not any(p.data.dim_buffers):
        ctx.warn_once(f"compute pass '{p.full_name}' dispatches no work: DIM_X, DIM_Y, DIM_Z = {counts}", p.loc)
    return counts
