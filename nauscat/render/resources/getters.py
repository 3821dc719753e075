"""What the image and buffer `<valueof>`s read (IMAGE_TEXTURE, BUFFER, BUFFER_BINDING,
BUFFER_MATERIAL): getters over a runtime's GPU data (buffers.GPUData), GL enums where the component is
an enum."""
from __future__ import annotations

from ...project import model as m
from .formats import ACCESS_GL, BUFFER_TYPE_GL, FORMAT_GL


def image_getter(gpu, v: m.ValueOf):
    """A getter of an IMAGE_TEXTURE valueof: the image a material binds at unit `v.id`."""
    rt, comp, unit, current = gpu.rt, v.component, v.id, v.context == "CURRENT"

    def value(dc):
        mat = dc.material if current else rt.materials.get(v.context)
        b = next((i for i in mat.images if i.unit == unit), None) if mat is not None else None
        if b is None:
            rt.warn_once(f"valueof '{v.uniform}' asks IMAGE_TEXTURE unit {unit}, but material "
                         f"'{mat.name if mat else v.context}' binds no image there", v.loc)
            return unit if comp == "UNIT" else 0
        if comp == "ACCESS":
            return ACCESS_GL[b.values["ACCESS"]]
        if comp == "INTERNAL_FORMAT":
            return FORMAT_GL[b.values["INTERNAL_FORMAT"] or rt.resources.texture_format(b.texture)]
        if comp == "TEX_ID":
            return rt.resources.texture(b.texture, b.loc).glo
        return b.values[comp]  # UNIT, LEVEL, CLEAR
    return value

def buffer_getter(gpu, v: m.ValueOf, qname: str | None = None):
    """A getter of a BUFFER valueof (or, without a context, of the buffer a binding names)."""
    rt, comp = gpu.rt, v.component

    def attribute(name: str):
        bdef = rt.project.buffer(name)
        if comp == "ID":
            return gpu.buffer(name, v.loc).glo
        if comp == "CLEAR":
            return int(bdef.values["CLEAR"] == "BY_FRAME")
        return bdef.values[comp]
    if qname is not None or v.type == "BUFFER":
        return lambda dc: attribute(qname or v.context)
    return attribute

def binding_getter(gpu, v: m.ValueOf):
    """A getter of a BUFFER_BINDING or BUFFER_MATERIAL valueof: the buffer a material binds at a point."""
    rt, comp, point, current = gpu.rt, v.component, v.id, v.context == "CURRENT"
    of_buffer = buffer_getter(gpu, v, qname=None) if v.type == "BUFFER_MATERIAL" else None

    def value(dc):
        mat = dc.material if current else rt.materials.get(v.context)
        b = next((x for x in mat.buffers if x.point == point), None) if mat is not None else None
        if b is None:
            rt.warn_once(f"valueof '{v.uniform}' asks the buffer at binding point {point}, but material "
                         f"'{mat.name if mat else v.context}' binds none there", v.loc)
            return 0
        if of_buffer is not None:
            return of_buffer(b.buffer)
        return BUFFER_TYPE_GL[b.kind] if comp == "TYPE" else b.values[comp]
    return value
