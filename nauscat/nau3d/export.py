"""`nauscat export --nau3d`: a loaded project written as a plain Nau3D project, one folder that Nau3D's
GLUT demo opens as it is. Every construct `constructs` lists is rewritten as its KINDS entry says:

- `size="output"` render targets get `<SIZE width= height=/>` at the export's output size;
- a map with `cameraOutside=`/`cameraInside=` is kept, without the attribute, in a pass whose camera it
  holds for (the camera's position as the project sets it), and left out (a comment says so) elsewhere;
- `sweep=`/`sweepGroup=` are left out, `-D` overrides become the constants' values;
- each shader stage is written as one file, its `#include`s inlined by the same expansion nauscat
  compiles (with `#line` markers; a comment at the top names the source-string numbers' files);
- a render target of height 1 gets height 2 (Nau3D makes no texture one texel tall);
- DEPTH_COMPONENT24 depth attachments become DEPTH_COMPONENT32F (Nau3D cannot make the former on Mesa);
- a uniform fed from a render target's SIZE (Nau3D always gives it (0, 0)) is fed from a RENDERER
  attribute of type IVEC2 the export adds, holding that target's size as the export writes it;
- a quad pass whose material reads CAMERA CURRENT gets a default pass before it with its camera and that
  camera's viewport, drawing an empty scene (Nau3D's quad pass sets no camera), and LIGHT CURRENT in a
  material a quad pass draws names the pass's light (Nau3D's quad pass sets no lights);
- texture images are copied beside it. Model files, scripts and buffer data files are not carried
  yet: a project that names one is refused, located.
The XML is rewritten with lxml, comments and layout kept."""
from __future__ import annotations

import math
import os
import re
import shutil

from ..errors import Diagnostic, Location, NauscatError
from ..project import model as m
from .constructs import library_paths

STAGE_SUFFIX = {"vs": "vert", "tc": "tesc", "te": "tese", "gs": "geom", "ps": "frag", "cs": "comp"}
EMPTY_SCENE = "nauscat (empty)"  # the scene the camera-setup passes draw: nothing
CUBE_FACES = ("filePosX", "fileNegX", "filePosY", "fileNegY", "filePosZ", "fileNegZ")


def _parse(path: str):
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, remove_blank_text=False)
    try:
        return etree.parse(path, parser)
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (1, 1)
        raise NauscatError(f"export writes the project's XML again and needs it well-formed: {exc.msg}",
                           Location.at(path, line, max(col, 1))) from None


def _write(tree, path: str) -> None:
    tree.write(path, xml_declaration=True, encoding="utf-8")


def _number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


class Exporter:
    """One export: the project, the output folder and size, and what was done (notes)."""

    def __init__(self, project: m.Project, out_dir: str, size: tuple[int, int] | None = None,
                 defines: dict[str, float] | None = None, pipeline: str | None = None):
        self.project = project
        self.pipeline = pipeline
        self.out = out_dir
        self.size = size or (project.width, project.height)
        self.defines = dict(defines or {})
        self.notes: list[Diagnostic] = []
        self._written: dict[str, str] = {}  # source path -> path relative to out
        self._sizes: dict[str, tuple[int, int]] = {}  # RENDERER IVEC2 attribute -> render target size

    def note(self, message: str, loc: Location | None = None) -> None:
        self.notes.append(Diagnostic("note", f"export: {message}", loc))

    def run(self) -> str:
        os.makedirs(self.out, exist_ok=True)
        libs = {path: self._unique(os.path.basename(path)) for path in library_paths(self.project)}
        for path, name in libs.items():
            self._library(path, name)
        target = os.path.join(self.out, os.path.basename(self.project.path))
        self._project_file(libs, target)
        return target

    def _unique(self, name: str, folder: str = "") -> str:
        stem, ext = os.path.splitext(name)
        rel, n = os.path.join(folder, name), 1
        while rel in self._written.values():
            n += 1
            rel = os.path.join(folder, f"{stem}_{n}{ext}")
        return rel

    # ------------------------------------------------------------------ the project file
    def _project_file(self, libs: dict[str, str], target: str) -> None:
        tree = _parse(self.project.path)
        root = tree.getroot()
        root.set("width", str(self.size[0]))
        root.set("height", str(self.size[1]))
        base = os.path.dirname(self.project.path)
        self._refuse_files(root, self.project.path)
        for c in root.iterfind("assets/constants/constant"):
            for attr in ("sweep", "sweepGroup"):
                c.attrib.pop(attr, None)
            if c.get("name") in self.defines:
                c.set("value", _number(self.defines[c.get("name")]))
        self._size_attributes(root)
        for lib in root.iterfind("assets/materialLibs/materialLib"):
            path = os.path.normpath(os.path.join(base, lib.get("filename", "")))
            if path in libs:
                lib.set("filename", libs[path])
        pipelines = root.find("pipelines")
        if self.pipeline and pipelines is not None:
            pipelines.set("default", self.pipeline)  # the one Nau3D runs
        for pl in root.iterfind("pipelines/pipeline"):
            for ps in list(pl.iterfind("pass")):
                self._maps(pl.get("name"), ps)
                self._camera_setup(pl.get("name"), ps)
        self._empty_scene(root)
        _write(tree, target)

    def _refuse_files(self, root, path: str) -> None:
        """Model files, scripts: named in the project, not carried by the export (yet)."""
        what = [(".//scene[@filename]", "filename", "a model file"), (".//scene/file", "name", "a model file"),
                (".//*[@script]", "file", "a script")]
        for xpath, attr, kind in what:
            for el in root.iterfind(xpath):
                raise NauscatError(f"export --nau3d does not carry {kind} ('{el.get(attr)}') yet; export a project "
                                   "without it, or copy the file beside the export", Location.at(path, el.sourceline))

    def _maps(self, pipeline: str, node) -> None:
        """Keep each camera-conditioned map only where it holds for the pass camera."""
        mp_nodes = list(node.iterfind("materialMaps/map"))
        if not any("cameraOutside" in n.attrib or "cameraInside" in n.attrib for n in mp_nodes):
            return
        p = next(x for x in self.project.get_pipeline(pipeline).passes if x.name == node.get("name"))
        camera = self.project.cameras.get(p.camera) if p.camera else None
        distance = math.sqrt(sum(x * x for x in camera.values["POSITION"][:3])) if camera else 0.0
        renderer = self.project.registry["RENDERER"].defaults()
        for el, mp in zip(mp_nodes, p.material_maps):
            if mp.condition is None:
                continue
            side = "cameraOutside" if mp.condition.side == "outside" else "cameraInside"
            radius = el.get(side)
            el.attrib.pop(side)
            if not mp.condition.holds(distance, renderer):
                from lxml import etree

                comment = etree.Comment(f" nauscat export: the map to {el.get('toMaterial')} is left out: {side}="
                                        f"{radius} does not hold for camera '{p.camera}' (distance {distance:.4g}) ")
                comment.tail = el.tail
                el.getparent().replace(el, comment)

    # ------------------------------------------------------------------ the libraries
    def _library(self, path: str, name: str) -> None:
        self._written[path] = name
        tree = _parse(path)
        root = tree.getroot()
        self._render_targets(root, path)
        self._target_sizes(root, path)
        self._quad_lights(root, path)
        self._textures(root, path)
        for sh in root.iterfind("shaders/shader"):
            self._shader(root.get("name"), sh, path)
        _write(tree, os.path.join(self.out, name))

    def _render_targets(self, root, path: str) -> None:
        from lxml import etree

        for rt in root.iterfind("renderTargets/renderTarget"):
            if "size" in rt.attrib:
                rt.attrib.pop("size")
                size = etree.Element("SIZE", width=str(self.size[0]), height=str(self.size[1]))
                size.tail = rt.text
                rt.insert(0, size)
                self.note(f"render target '{rt.get('name')}': <SIZE width=\"{self.size[0]}\" height=\"{self.size[1]}\"/>"
                          " for size=\"output\"", Location.at(path, rt.sourceline))
            size = rt.find("SIZE")
            definition = self.project.libraries[root.get("name")].render_targets.get(rt.get("name"))
            if size is not None and definition is not None and not definition.follows_output and definition.size[1] == 1:
                size.set("height", "2")
                self.note(f"render target '{rt.get('name')}': height 2 for 1 (Nau3D makes no texture one texel tall)",
                          Location.at(path, size.sourceline))
            for depth in rt.iterfind("depth"):
                if depth.get("internalFormat") == "DEPTH_COMPONENT24":
                    depth.set("internalFormat", "DEPTH_COMPONENT32F")

    def _exported_size(self, qname: str) -> tuple[int, int] | None:
        rt = self.project.render_target(qname)
        if rt is None:
            return None
        w, h = self.size if rt.follows_output else rt.size
        return w, 2 if h == 1 and not rt.follows_output else h

    def _drawn_by(self, material: str) -> list[m.Pass]:
        """The passes of the pipeline Nau3D runs that draw `material` (a quad pass's own, or mapped to)."""
        name = self.pipeline or self.project.active_pipeline
        return [p for p in self.project.get_pipeline(name).passes
                if getattr(p.data, "material", None) == material or any(mp.to_material == material
                                                                         for mp in p.material_maps)]

    def _target_sizes(self, root, path: str) -> None:
        """Nau3D's AttributeValues::getProp returns a UIVEC2 property from its UIVEC3 table, which holds
        nothing for a render target's SIZE: such a uniform reads (0, 0) in Nau3D. The export feeds it from
        a RENDERER attribute holding the size instead (one per target; left as it is, with a note, where
        the passes that draw the material write targets of different sizes)."""
        lib = root.get("name")
        for mat in root.iterfind("materials/material"):
            for v in mat.iterfind("shader/values/valueof"):
                if v.get("type") != "RENDER_TARGET" or v.get("component") != "SIZE":
                    continue
                context, loc = v.get("context", "CURRENT"), Location.at(path, v.sourceline)
                targets = ([p.render_target for p in self._drawn_by(f"{lib}::{mat.get('name')}") if p.render_target]
                           if context == "CURRENT" else [context if "::" in context else f"{lib}::{context}"])
                sizes = {t: self._exported_size(t) for t in dict.fromkeys(targets)}
                if len(set(sizes.values())) != 1 or None in sizes.values():
                    self.note(f"material '{mat.get('name')}': uniform '{v.get('uniform')}' left reading "
                              f"RENDER_TARGET SIZE (Nau3D gives (0, 0)): its passes write {sorted(sizes) or 'no target'}",
                              loc)
                    continue
                target, size = next(iter(sizes.items()))
                attr = "nauscatSize_" + re.sub(r"\W", "_", target.replace("::", "_"))
                self._sizes[attr] = size
                for key in ("context", "id"):
                    v.attrib.pop(key, None)
                v.set("type", "RENDERER")
                v.set("component", attr)
                self.note(f"material '{mat.get('name')}': uniform '{v.get('uniform')}' from RENDERER '{attr}' "
                          f"({size[0]}, {size[1]}), the size of '{target}' (Nau3D reads RENDER_TARGET SIZE as (0, 0))",
                          loc)

    def _quad_lights(self, root, path: str) -> None:
        """Nau3D's PassQuad::prepare sets no lights, and every other pass removes its own when it ends
        (Pass::restore): in a quad pass LIGHT CURRENT reads Nau3D's default light. The export names the
        light the passes that draw the material have (left as it is, with a note, where they differ)."""
        lib = root.get("name")
        for mat in root.iterfind("materials/material"):
            passes = self._drawn_by(f"{lib}::{mat.get('name')}")
            if not any(p.pass_class == "quad" for p in passes):
                continue
            for v in mat.iterfind("shader/values/valueof"):
                if v.get("type") != "LIGHT" or v.get("context", "CURRENT") != "CURRENT":
                    continue
                index = int(v.get("id", "0"))
                named = {p.lights[index] if index < len(p.lights) else None for p in passes}
                loc = Location.at(path, v.sourceline)
                if len(named) != 1 or None in named:
                    self.note(f"material '{mat.get('name')}': uniform '{v.get('uniform')}' left reading LIGHT CURRENT "
                              f"(a quad pass in Nau3D sets no light): its passes have {sorted(map(str, named))}", loc)
                    continue
                v.set("context", next(iter(named)))  # id kept: Nau3D reads a named light's DIRECTION wrong without it
                self.note(f"material '{mat.get('name')}': uniform '{v.get('uniform')}' from LIGHT '{v.get('context')}', "
                          "its quad pass's (a quad pass in Nau3D sets no light)", loc)

    def _camera_setup(self, pipeline: str, node) -> None:
        """Nau3D's PassQuad::prepare does not set the pass's camera either: CAMERA CURRENT reads the camera an
        earlier pass set (none on the first frame: Nau3D crashes in GLUniform::setValues), and a camera
        only a quad pass names keeps the inverse projection it had at load (Camera::updateProjection does
        not rebuild the inverses when the window's size changes). Before such a quad pass the export puts
        a default pass with its camera and that camera's viewport, which draws nothing and clears nothing:
        it makes the camera current and rebuilds its matrices (Pass::setupCamera, Camera::setViewport)."""
        from lxml import etree

        if node.get("class") != "quad" or node.find("camera") is None:
            return
        p = next(x for x in self.project.get_pipeline(pipeline).passes if x.name == node.get("name"))
        drawn = [getattr(p.data, "material", None), *(mp.to_material for mp in p.material_maps)]
        mats = [self.project.material(q) for q in drawn if q]
        if not any(v.type == "CAMERA" and v.context == "CURRENT" for mat in mats if mat for v in mat.values):
            return
        setup = etree.Element("pass", {"class": "default", "name": f"{node.get('name')} (nauscat: camera)"})
        etree.SubElement(etree.SubElement(setup, "scenes"), "scene", name=EMPTY_SCENE)
        etree.SubElement(setup, "camera", name=p.camera)
        viewport = self.project.cameras[p.camera].values.get("viewport")
        if viewport:
            etree.SubElement(setup, "viewport", name=viewport)
        for tag in ("COLOR_CLEAR", "DEPTH_CLEAR"):
            etree.SubElement(setup, tag, value="false")
        setup.tail = node.tail
        node.addprevious(etree.Comment(f" nauscat export: the pass below sets camera '{p.camera}' for quad pass "
                                       f"'{node.get('name')}' (a quad pass in Nau3D sets no camera) "))
        node.getprevious().tail = node.tail
        node.addprevious(setup)
        self.note(f"pass '{pipeline}#{node.get('name')}': a default pass before it sets camera '{p.camera}' (a quad "
                  "pass in Nau3D sets no camera)", Location.at(self.project.path, node.sourceline))

    @staticmethod
    def _empty_scene(root) -> None:
        """The empty scene of the camera-setup passes (`_camera_setup`), where one of them is written."""
        from lxml import etree

        if root.find(f".//pass/scenes/scene[@name='{EMPTY_SCENE}']") is None:
            return
        scenes = root.find("assets/scenes")
        if scenes is None:
            scenes = etree.SubElement(root.find("assets"), "scenes")
        el = etree.SubElement(scenes, "scene", name=EMPTY_SCENE)
        el.addprevious(etree.Comment(" nauscat export: drawn by the camera-setup passes: nothing "))

    def _size_attributes(self, root) -> None:
        """The RENDERER IVEC2 attributes `_target_sizes` refers to, in the project's <attributes>."""
        from lxml import etree

        if not self._sizes:
            return
        assets = root.find("assets")
        attributes = assets.find("attributes")
        if attributes is None:
            attributes = etree.SubElement(assets, "attributes")
        indent = "\n" + "\t" * 3
        if len(attributes):
            attributes[-1].tail = indent
        attributes.append(etree.Comment(" nauscat export: render target sizes (Nau3D reads RENDER_TARGET SIZE as "
                                        "(0, 0)) "))
        attributes[-1].tail = indent
        for name, (w, h) in self._sizes.items():
            el = etree.SubElement(attributes, "attribute", type="RENDERER", name=name, data="IVEC2", x=str(w), y=str(h))
            el.tail = indent
        el.tail = indent[:-1]

    def _copy(self, src: str, folder: str) -> str:
        if src not in self._written:
            rel = self._unique(os.path.basename(src), folder)
            os.makedirs(os.path.join(self.out, folder), exist_ok=True)
            shutil.copyfile(src, os.path.join(self.out, rel))
            self._written[src] = rel
        return self._written[src]

    def _textures(self, root, path: str) -> None:
        base = os.path.dirname(path)
        for tex in root.iterfind("textures/*"):
            for attr in ("filename",) + CUBE_FACES:
                if tex.get(attr):
                    tex.set(attr, self._copy(os.path.normpath(os.path.join(base, tex.get(attr))), "textures"))

    def _shader(self, lib: str, node, path: str) -> None:
        from ..render.resources.shaders import expand

        qualified = f"{lib}::{node.get('name')}"
        definition = self.project.libraries[lib].shaders.get(node.get("name"))
        if definition is None:
            return
        for stage, files in definition.stages.items():
            source = expand(files, definition.loc, self.project.access)
            header = "".join(f"// source string {i}: {os.path.relpath(f, os.path.dirname(path))}\n"
                             for i, f in enumerate(source.files))
            first, _, rest = source.text.partition("\n")
            rel = self._unique(f"{node.get('name')}.{STAGE_SUFFIX.get(stage, stage)}".replace(" ", "_"), "shaders")
            os.makedirs(os.path.join(self.out, "shaders"), exist_ok=True)
            with open(os.path.join(self.out, rel), "w", encoding="utf-8") as fh:
                fh.write(f"{first}\n// written by nauscat export --nau3d: one file, #includes inlined\n{header}{rest}")
            self._written[f"{qualified}:{stage}"] = rel
            for child in list(node.iterfind(stage)):
                node.remove(child)
            node.set(stage, rel)


def export_nau3d(project: m.Project, out_dir: str, size: tuple[int, int] | None = None,
                 defines: dict[str, float] | None = None, pipeline: str | None = None) -> tuple[str, list[Diagnostic]]:
    """Write `project` as a plain Nau3D project in `out_dir` (Nau3D runs `pipeline`, default the
    project's); the project file's path and the notes."""
    ex = Exporter(project, out_dir, size, defines, pipeline)
    return ex.run(), ex.notes
