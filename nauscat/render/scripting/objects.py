"""getAttr/setAttr on the attribute-bearing objects beyond RENDERER, CAMERA, LIGHT and PASS, found by
type and name as Nau3D's Nau::getObjectAttributes finds them (nau/src/nau/nau.cpp):

- VIEWPORT `name` (CURRENT: the current pass's viewport): ORIGIN, SIZE, CLEAR_COLOR, FULL, RATIO are
  settable; the ABSOLUTE_* values are computed from them when read;
- COLOR `Lib::material`: the material's AMBIENT, DIFFUSE, SPECULAR, EMISSION, SHININESS;
- IMAGE_TEXTURE `Lib::material`, id = the image unit: LEVEL, ACCESS, INTERNAL_FORMAT, CLEAR of the
  material's image binding there (the corpus's voxel mipmapping walks LEVEL this way);
- TEXTURE `Lib::texture`, RENDER_TARGET `Lib::target`, BUFFER `Lib::buffer`, SCENE `name`: read;
  nauscat makes these once, before the first frame, so a script setting one is told so, located.

What a script sets lives in the runtime's copies (a material is cloned into the runtime's own the first
time a script changes it), never in the loaded project; the GPU bindings made from the material before
are dropped, so the next draw binds what the script set."""
from __future__ import annotations

from typing import Any, Callable

from ...errors import NauscatError
from ...project import model as m

TYPES = ("VIEWPORT", "COLOR", "IMAGE_TEXTURE", "TEXTURE", "RENDER_TARGET", "BUFFER", "SCENE")
# Nau3D's other attribute-bearing types (Nau::getObjectAttributes), which nauscat's scripts do not reach
NOT_SCRIPTABLE = ("SPHERE", "GRID", "SCENE_OBJECT", "STATE", "TEXTURE_MATERIAL", "TEXTURE_SAMPLER", "TEXTURE_BINDING",
                  "ARRAY_OF_IMAGE_TEXTURES", "ARRAY_OF_TEXTURES_BINDING", "BUFFER_MATERIAL", "BUFFER_BINDING",
                  "PASS_PRE_PROCESS_TEXTURE", "PASS_POST_PROCESS_TEXTURE", "PASS_PRE_PROCESS_BUFFER",
                  "PASS_POST_PROCESS_BUFFER")


class Watched(dict):
    """The runtime's copy of an object's values: a script's write calls `changed` after it lands."""

    def __init__(self, values: dict, changed: Callable[[], None]):
        super().__init__(values)
        self.changed = changed

    def __setitem__(self, key: str, value: Any) -> None:
        super().__setitem__(key, value)
        self.changed()


class Fixed(dict):
    """Values a script may read but not set: nauscat made the object before the first frame."""

    def __init__(self, values: dict, why: str):
        super().__init__(values)
        self.why = why

    def __setitem__(self, key: str, value: Any) -> None:
        raise NauscatError(f"{self.why}; a script cannot change {key} (getAttr reads it)")


def target(rt, type_name: str, context: str, component: str, index: int, current: m.Pass | None):
    """(the values getAttr reads and setAttr writes, the attribute's definition) of one object."""
    adef = rt.project.registry[type_name][component]
    return FINDERS[type_name](rt, context, component, index, current), adef


def _viewport(rt, context: str, component: str, index: int, current: m.Pass | None) -> dict:
    name = context
    if context == "CURRENT":
        p = current if current is not None else rt.sequencer.current_pass()
        name = m.pass_viewport(p, rt.cameras) if p is not None else None
        if name is None:
            raise NauscatError("getAttr/setAttr: VIEWPORT CURRENT: the current pass draws into no named viewport")
    if name not in rt.viewports:
        raise NauscatError(f"getAttr/setAttr: no viewport '{name}'; viewports: {', '.join(rt.viewports) or '(none)'}")
    values = rt.viewports[name]
    if component.startswith("ABSOLUTE_"):  # computed from the others, as the draw computes them
        return Fixed(rt.views.viewport_values(name), f"VIEWPORT.{component} is computed from ORIGIN, SIZE and RATIO")
    return values


def _material(rt, context: str, what: str) -> m.MaterialDef:
    """The runtime's own copy of material `context` (Lib::material), made the first time it is needed."""
    if context == "CURRENT":
        raise NauscatError(f"getAttr/setAttr: {what} needs the material's name (Lib::material): a script runs "
                           "between draws, where no material is current")
    materials = rt.materials
    own = materials.own.get(context)
    if own is not None:
        return own
    mat = materials.get(context)
    if mat is None:
        lib = rt.project.libraries.get(context.partition("::")[0])
        known = (f"materials of '{lib.name}': {', '.join(f'{lib.name}::{q}' for q in lib.materials) or '(none)'}"
                 if lib is not None else f"libraries: {', '.join(rt.project.libraries)}")
        raise NauscatError(f"getAttr/setAttr: no material '{context}' (give its qualified name, Lib::material); "
                           f"{known}")
    mat = mat.clone(context)
    forget = _forget_bindings(rt, context)
    mat.color = Watched(mat.color, forget)
    mat.images = [m.ImageBinding(b.unit, b.texture, Watched(b.values, forget), b.loc) for b in mat.images]
    materials.own[context] = mat
    forget()
    return mat


def _forget_bindings(rt, qname: str) -> Callable[[], None]:
    def forget() -> None:  # the GPU bindings made from the material, rebuilt at its next draw
        items = rt.gpu.items
        for key in [k for k in items if k[1] == qname]:
            del items[key]
    return forget


def _color(rt, context: str, component: str, index: int, current) -> dict:
    return _material(rt, context, "COLOR").color


def _image(rt, context: str, component: str, index: int, current) -> dict:
    mat = _material(rt, context, "IMAGE_TEXTURE")
    binding = next((b for b in mat.images if b.unit == index), None)
    if binding is None:
        units = ", ".join(str(b.unit) for b in mat.images) or "none"
        raise NauscatError(f"getAttr/setAttr: material '{context}' binds no image texture at unit {index}; its "
                           f"image units: {units}")
    if component == "UNIT":
        return Fixed({"UNIT": binding.unit}, "IMAGE_TEXTURE.UNIT is the binding's id")
    return binding.values


def _texture(rt, context: str, component: str, index: int, current) -> dict:
    if rt.project.texture(context) is None and rt.project.attachment_owner(context) is None:
        raise NauscatError(f"getAttr/setAttr: no texture '{context}' (give its qualified name, Lib::texture)")
    info = rt.texture_info(None, None, context)
    return Fixed(info, f"texture '{context}' is made once, before the first frame")


def _render_target(rt, context: str, component: str, index: int, current) -> dict:
    target_def = rt.project.render_target(context)
    if target_def is None:
        raise NauscatError(f"getAttr/setAttr: no render target '{context}' (give its qualified name, Lib::target)")
    return Fixed(target_def.values, f"render target '{context}' is made once, before the first frame")


def _buffer(rt, context: str, component: str, index: int, current) -> dict:
    bdef = rt.project.buffer(context)
    if bdef is None:
        raise NauscatError(f"getAttr/setAttr: no buffer '{context}' (give its qualified name, Lib::buffer)")
    values = dict(bdef.values)
    if component == "ID":
        values["ID"] = rt.gpu.buffer(context, None).glo
    return Fixed(values, f"buffer '{context}' is made once, before the first frame (setBuffer writes its content)")


def _scene(rt, context: str, component: str, index: int, current) -> dict:
    scene = rt.project.scenes.get(context)
    if scene is None:
        raise NauscatError(f"getAttr/setAttr: no scene '{context}'; scenes: {', '.join(rt.project.scenes)}")
    return Fixed(scene.values, f"scene '{context}' is placed once, before the first frame")


FINDERS = {"VIEWPORT": _viewport, "COLOR": _color, "IMAGE_TEXTURE": _image, "TEXTURE": _texture,
           "RENDER_TARGET": _render_target, "BUFFER": _buffer, "SCENE": _scene}
