"""Draw items: what a drawing pass issues per object — a VAO of the object's mesh and the program of
its material, the uniforms the material's `<valueof>`s feed, its textures and samplers, its GL state —
built once per pass (and per state of the pass's camera conditions), then drawn every frame in ORDER
(and, where a state sets ORDER_TYPE, by distance from the camera within an ORDER)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import moderngl
import numpy as np

from ...errors import ShaderError
from ...project import model as m
from ..resources.textures import check_samplers
from ...geometry.transforms import normal_matrix
from ..resources.uniforms import Binding, bind_program


@dataclass
class DrawItem:
    vao: Any
    bindings: list[Binding]
    textures: list[tuple[int, Any, Any]]  # (unit, texture, sampler)
    state: tuple
    order: int
    model: np.ndarray
    model_normal: np.ndarray  # inverse-transpose of the model's 3×3, computed once
    material: m.MaterialDef
    mode: int
    centre: np.ndarray  # world-space centre of the mesh's bounds (ORDER_TYPE sorting)
    order_type: str | None  # FRONT_TO_BACK / BACK_TO_FRONT when the state sets it
    gpu: Any = None  # image textures, buffers and uniform blocks (render/buffers.ItemGPU), if any


def build_items(rt, sources: list[tuple]) -> list[DrawItem]:
    """Draw items for (scene item, material) pairs, sorted by their state's ORDER (stable)."""
    items: list[DrawItem] = []
    for si, material in sources:
        state_def = rt.project.state(material.state) if material.state else None
        order = state_def.values["ORDER"] if state_def else 0
        if order < 0:
            continue  # Nau3D: a negative ORDER is not drawn
        if material.shader is None:
            raise ShaderError(f"material '{material.name}' has no shader", material.loc)
        prog = rt.resources.program(material.shader, material.loc)
        bindings = bind_program(prog, material, rt)
        textures = []
        for tb in material.textures:
            tex = rt.resources.texture(tb.texture, tb.loc)
            textures.append((tb.unit, tex, rt.resources.sampler(tb.sampler, id(tex) in rt.resources.mipmapped)))
        check_samplers(rt, material, bindings, textures)
        vao = rt.resources.vao(si.mesh, prog)
        mode = MODES[si.mesh.primitive]
        if prog.geometry_input is not None and prog.geometry_input != mode:
            raise ShaderError(geometry_input_mismatch(prog.geometry_input, si.mesh, material), material.loc)
        lo, hi = si.mesh.bounds()
        centre = (si.model @ np.append((lo + hi) / 2.0, 1.0))[:3]
        order_type = state_def.values["ORDER_TYPE"] if state_def and "ORDER_TYPE" in state_def.explicit else None
        items.append(DrawItem(vao, bindings, textures, rt.states.state_of(state_def), order, si.model,
                              normal_matrix(si.model), material, mode, centre, order_type,
                              rt.gpu.item(prog, material)))
    items.sort(key=lambda it: it.order)  # stable: equal orders keep scene order
    return items


MODES = {"TRIANGLES": moderngl.TRIANGLES, "LINES": moderngl.LINES, "TRIANGLES_ADJACENCY": moderngl.TRIANGLES_ADJACENCY,
         # the other primitives a scene's <buffers> may name
         "POINTS": moderngl.POINTS, "TRIANGLE_STRIP": moderngl.TRIANGLE_STRIP, "TRIANGLE_FAN": moderngl.TRIANGLE_FAN,
         "LINE_LOOP": moderngl.LINE_LOOP}
_GS_INPUTS = {moderngl.POINTS: "points", moderngl.LINES: "lines", moderngl.LINES_ADJACENCY: "lines_adjacency",
              moderngl.TRIANGLES: "triangles", moderngl.TRIANGLES_ADJACENCY: "triangles_adjacency"}


def geometry_input_mismatch(gs_input: int, mesh, material: m.MaterialDef) -> str:
    """Why a mesh cannot be drawn with a geometry shader (GL would refuse the draw)."""
    want = _GS_INPUTS.get(gs_input, str(gs_input))
    text = (f"the geometry shader of material '{material.name}' takes {want}, but mesh '{mesh.name}' is drawn as "
            f"{mesh.primitive.lower()}")
    if want == "triangles_adjacency" and mesh.primitive == "TRIANGLES":
        text += "; give its scene param=\"USE_ADJACENCY\" (Nau3D builds the adjacency then)"
    elif mesh.primitive == "TRIANGLES_ADJACENCY":
        text += " (its scene has param USE_ADJACENCY)"
    return text


def depth_sorted(items: list[DrawItem], eye: np.ndarray) -> list[DrawItem]:
    """Items whose state sets ORDER_TYPE sorted by distance within their ORDER; the rest keep their
    place (Nau3D sorts a queue by distance to the camera: near first, or far first). Call it only
    for lists with such items (`needs_sorting`)."""
    out: list[DrawItem] = []
    start = 0
    while start < len(items):
        end = start
        while end < len(items) and items[end].order == items[start].order:
            end += 1
        group = items[start:end]
        ordered = [it for it in group if it.order_type]
        if ordered:
            far_first = ordered[0].order_type == "BACK_TO_FRONT"
            ordered.sort(key=lambda it: float(np.sum((it.centre - eye) ** 2)), reverse=far_first)
            it_ordered = iter(ordered)
            group = [next(it_ordered) if it.order_type else it for it in group]
        out += group
        start = end
    return out


def needs_sorting(items: list[DrawItem]) -> bool:
    return any(it.order_type for it in items)


def draw(rt, fbo, items: list[DrawItem], values: dict, instances: int) -> None:
    """Issue the draws: state changes by identity, uniforms uploaded only when their bytes change."""
    dc = rt.dc
    pass_depth = (bool(values["DEPTH_ENABLE"]), values["DEPTH_FUNC"], bool(values["DEPTH_MASK"]))
    colour_enable = bool(values["COLOR_ENABLE"])
    applied = None
    written = rt.uniform_bytes  # last bytes sent to each uniform: GL keeps them per program
    pass_values: dict[tuple, bytes] = {}
    states = rt.states
    sampled = rt.sampled
    for item in items:
        state = item.state
        if state is not applied:
            states.apply(fbo, state, pass_depth, colour_enable)
            applied = state
        for unit, tex, smp in item.textures:
            tex.use(location=unit)
            smp.use(location=unit)
        if item.textures:
            sampled.update(id(t) for _u, t, _s in item.textures)
        dc.model = item.model
        dc.model_normal = item.model_normal
        dc.material = item.material
        if item.gpu is not None:
            item.gpu.bind(dc)
        for b in item.bindings:
            if b.per_draw:
                data = b.bytes_for(dc)
            else:
                data = pass_values.get(b.pass_key)
                if data is None:
                    data = pass_values[b.pass_key] = b.bytes_for(dc)
            if written.get(b.uniform_key) != data:
                b.uniform.write(data)
                written[b.uniform_key] = data
        item.vao.render(item.mode, instances=instances)
        for unit, _tex, smp in item.textures:
            smp.clear(location=unit)
    states.reset()
