"""What in a loaded project Nau3D itself does not read, or reads and then fails on, each located.

Checked against Nau3D's source (github.com/Nau3D/nau) and its GLUT demo on this machine's llvmpipe:
- `projectLoader.cpp` `loadMatLibRenderTargets` reads a render target's name and its child tags only,
  so `size="output"` leaves SIZE at its default (0, 0); `GLTexture::build` then makes no storage for a
  texture whose height is not above 1, the framebuffer gets names that are not textures
  (`GL_INVALID_VALUE in glFramebufferTexture(non-existent texture N)`), `checkStatus` fails ("No
  images are attached to the framebuffer") and the loader throws: Nau3D stops;
- `GLTexture::build` makes storage only for a texture taller than one texel: a render target of
  height 1 gets names that are not textures, as above, and Nau3D stops;
- its texture table makes DEPTH_COMPONENT24 with type UNSIGNED_INT_24_8, which Mesa refuses for
  GL_DEPTH_COMPONENT (`GL_INVALID_OPERATION in glTexImage2D`): the target is incomplete, Nau3D stops;
- `attributeValues.cpp` `AttributeValues::getProp` returns a UIVEC2 property from its UIVEC3 table
  (`m_UInt3Props`), where a render target's SIZE (UIVEC2) never is: a uniform fed from RENDER_TARGET
  SIZE reads (0, 0) in Nau3D, whatever the target (a shader dividing gl_FragCoord by it gets inf);
- `passQuad.cpp` `PassQuad::prepare` sets neither the pass's camera nor its lights (`Pass::prepare`'s
  setupCamera/setupLights), and `Pass::restore` removes a pass's lights when it ends: in a quad pass
  CAMERA CURRENT is the camera an earlier pass set (null on the first frame when none did: Nau3D
  crashes in `GLUniform::setValues`), with the inverse projection it had when last set up
  (`Camera::updateProjection` rebuilds no inverses when the window's size changes), and LIGHT CURRENT
  is Nau3D's default light;
- `glProgram.cpp` hands each shader file to the compiler as it is: there is no `#include`;
- a map's `cameraOutside=`/`cameraInside=` and a constant's `sweep=`/`sweepGroup=` are attributes
  Nau3D never asks for: the map applies wherever the camera is, the sweep is dropped;
- `pipeline.cpp` decides RUN_ONCE, SKIP_FIRST_FRAME, RUN_EVEN and RUN_ODD on the renderer's FRAME_COUNT,
  one count for the whole run; nauscat counts each pipeline of a RUN_ALL sequence from 0."""
from __future__ import annotations

import os
import re
from dataclasses import dataclass

from ..errors import Diagnostic, Location
from ..project import model as m
from ..project.xmlread import Node, read_file

# kind -> (what Nau3D does with it, what `nauscat export --nau3d` writes instead)
KINDS = {
    "size-output": ("Nau3D reads a render target's size only from <SIZE width= height=/>: the target stays 0x0, "
                    "its textures are never made and Nau3D stops ('No images are attached to the framebuffer')",
                    "export writes <SIZE/> at the output size"),
    "camera-side": ("Nau3D ignores the attribute and applies the map wherever the camera is",
                    "export keeps the map, without the attribute, only in the passes whose camera it holds for"),
    "sweep": ("Nau3D ignores it (harmless: the constant keeps its value)", "export leaves it out"),
    "include": ("Nau3D gives each shader file to the GL compiler as it is, and GLSL has no #include",
                "export writes each stage as one file with its includes inlined"),
    "height-one": ("Nau3D makes storage only for textures taller than one texel: the target's textures are never "
                   "made (GL_INVALID_VALUE in glFramebufferTexture) and Nau3D stops",
                   "export writes height 2, both rows drawn alike (a shader reading it at v = 0.5 gets the same value; "
                   "one that uses gl_FragCoord.y or the height may not)"),
    "depth24": ("Nau3D makes DEPTH_COMPONENT24 with type UNSIGNED_INT_24_8, which Mesa refuses "
                "(GL_INVALID_OPERATION in glTexImage2D): the target is incomplete and Nau3D stops",
                "export writes DEPTH_COMPONENT32F"),
    "rt-size": ("Nau3D feeds the uniform (0, 0): AttributeValues::getProp reads a UIVEC2 property from its UIVEC3 "
                "table, which holds no render target SIZE",
                "export feeds it from a RENDERER IVEC2 attribute holding the size of the target the material's passes "
                "write"),
    "quad-camera": ("Nau3D's quad pass sets no camera: CAMERA CURRENT is the camera an earlier pass set, null on the "
                    "first frame when none did (Nau3D crashes, SIGSEGV in GLUniform::setValues), its inverse "
                    "projection stale",
                    "export puts a default pass with the pass's camera and that camera's viewport (drawing an empty "
                    "scene) before it"),
    "quad-light": ("Nau3D's quad pass sets no lights (and every other pass removes its own): LIGHT CURRENT is "
                   "Nau3D's default light",
                   "export names the light of the passes that draw the material"),
    "frame-count": ("Nau3D counts frames once for the whole run (FRAME_COUNT), nauscat from 0 in each pipeline of "
                    "a RUN_ALL sequence: in a pipeline after the first, Nau3D runs this pass on other frames",
                    "export keeps it: plain Nau3D has no per-pipeline frame count"),
}
FRAME_MODES = ("RUN_ONCE", "SKIP_FIRST_FRAME", "RUN_EVEN", "RUN_ODD")
_INCLUDE = re.compile(r'^\s*#\s*include\s+[<"]([^">]+)[">]')


@dataclass(frozen=True)
class Construct:
    kind: str  # a key of KINDS
    what: str  # the construct as written
    location: Location

    @property
    def nau3d(self) -> str:
        return KINDS[self.kind][0]

    def diagnostic(self) -> Diagnostic:
        nau3d, export = KINDS[self.kind]
        return Diagnostic("warning", f"not Nau3D ({self.kind}): {self.what}: {nau3d}; {export}", self.location)


def own_libraries(project: m.Project) -> dict[str, m.MaterialLib]:
    """The project's own material libraries (not nauscat's built-in one) by file, in load order."""
    from ..project.loader import BUILTIN_MLIB

    return {lib.path: lib for lib in project.libraries.values() if os.path.abspath(lib.path) != BUILTIN_MLIB}


def library_paths(project: m.Project) -> list[str]:
    return list(own_libraries(project))


def find_constructs(project: m.Project) -> list[Construct]:
    """Every construct of the project, its libraries and its shader files that Nau3D does not read."""
    found = _project_file(read_file(project.path))
    for path, lib in own_libraries(project).items():
        found += _library_file(read_file(path), lib)
    found += _includes(project)
    return found + _quad_current(project)


def _children(node: Node | None, *tags: str) -> list[Node]:
    """The elements at the path `tags` below `node`."""
    nodes = [node] if node is not None else []
    for tag in tags:
        nodes = [c for n in nodes for c in n.findall(tag)]
    return nodes


def _project_file(root: Node) -> list[Construct]:
    found = []
    for c in _children(root, "assets", "constants", "constant"):
        for attr in ("sweep", "sweepGroup"):
            if attr in c.attrs:
                found.append(Construct("sweep", f"{attr}=\"{c.get(attr)}\" on constant '{c.get('name')}'",
                                       c.attr_loc(attr)))
    pipelines = root.find("pipelines")
    for mp in _children(pipelines, "pipeline", "pass", "materialMaps", "map"):
        for attr in ("cameraOutside", "cameraInside"):
            if attr in mp.attrs:
                found.append(Construct("camera-side", f"{attr}=\"{mp.get(attr)}\" on the map to "
                                       f"'{mp.get('toMaterial')}'", mp.attr_loc(attr)))
    if pipelines is not None and pipelines.get("mode") == "RUN_ALL":
        for pipeline in pipelines.findall("pipeline")[1:]:
            for mode in _children(pipeline, "pass", "mode"):
                if mode.get("value") in FRAME_MODES:
                    found.append(Construct("frame-count", f"<mode value=\"{mode.get('value')}\"/> in pipeline "
                                           f"'{pipeline.get('name')}' of a RUN_ALL sequence", mode.attr_loc("value")))
    return found


def _library_file(root: Node, lib: m.MaterialLib) -> list[Construct]:
    found = []
    for rt in _children(root, "renderTargets", "renderTarget"):
        if "size" in rt.attrs:
            found.append(Construct("size-output", f"size=\"{rt.get('size')}\" on render target '{rt.get('name')}'",
                                   rt.attr_loc("size")))
        definition = lib.render_targets.get(rt.get("name"))
        if definition is not None and not definition.follows_output and definition.size[1] == 1:
            size = rt.find("SIZE")
            found.append(Construct("height-one", f"render target '{rt.get('name')}' of height 1",
                                   size.attr_loc("height") if size is not None else rt.loc))
        for depth in rt.findall("depth"):
            if depth.get("internalFormat") == "DEPTH_COMPONENT24":
                found.append(Construct("depth24", f"internalFormat=\"DEPTH_COMPONENT24\" on the depth of render "
                                       f"target '{rt.get('name')}'", depth.attr_loc("internalFormat")))
    for mat in _children(root, "materials", "material"):
        for v in _children(mat, "shader", "values", "valueof"):
            if v.get("type") == "RENDER_TARGET" and v.get("component") == "SIZE":
                found.append(Construct("rt-size", f"uniform '{v.get('uniform')}' of material '{mat.get('name')}' "
                                       "from RENDER_TARGET SIZE", v.attr_loc("component")))
    return found


def _quad_current(project: m.Project) -> list[Construct]:
    """The CAMERA and LIGHT CURRENT values of the materials quad passes draw, each once. A quad pass
    right after a scene pass with its camera (what the export writes) has its camera."""
    found, seen = [], set()
    for pl in project.pipelines:
        for i, p in enumerate(pl.passes):
            if p.pass_class != "quad":
                continue
            before = pl.passes[i - 1] if i else None
            has_camera = (before is not None and before.pass_class == "default" and p.camera is not None
                          and before.camera == p.camera)
            for q in [getattr(p.data, "material", None), *(mp.to_material for mp in p.material_maps)]:
                mat = project.material(q) if q else None
                for v in mat.values if mat else []:
                    if v.context != "CURRENT" or v.type not in ("CAMERA", "LIGHT") or (v.type == "CAMERA" and has_camera):
                        continue
                    key = (v.type, v.loc.path, v.loc.line_col)
                    if key not in seen:
                        seen.add(key)
                        found.append(Construct(f"quad-{v.type.lower()}", f"uniform '{v.uniform}' of material '{q}' "
                                               f"from {v.type} CURRENT, drawn by quad pass '{p.full_name}'", v.loc))
    return found


def _includes(project: m.Project) -> list[Construct]:
    """Every #include directive of the shader files the project's libraries name, and of the files
    those include, once each (a file shared by several shaders is listed once)."""
    from ..project.loader import BUILTIN_MLIB

    builtin = os.path.dirname(BUILTIN_MLIB)
    files = [f for lib in project.libraries.values() for sh in lib.shaders.values()
             for stage in sh.stages.values() for f in stage if not os.path.abspath(f).startswith(builtin + os.sep)]
    found, seen = [], set()
    todo = list(dict.fromkeys(files))
    while todo:
        path = todo.pop(0)
        if path in seen or not os.path.isfile(path):
            continue
        seen.add(path)
        with open(path, encoding="utf-8", errors="replace") as fh:
            for number, line in enumerate(fh, start=1):
                inc = _INCLUDE.match(line)
                if inc:
                    found.append(Construct("include", f"#include \"{inc.group(1)}\"",
                                           Location.at(path, number, line.index("#") + 1)))
                    todo.append(os.path.normpath(os.path.join(os.path.dirname(path), inc.group(1))))
    return found
