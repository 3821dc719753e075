"""The pass-class contract, and what the drawing classes share.

Three sides, as in Falcor's RenderPass:
- schema (for the loader): `tags` names the common child tags the loader reads for this class,
  `own_tags` maps the class's own tags to its methods, `declare` adds the class's own PASS
  attributes to the registry, `new_data` makes the class's own parsed fields (`Pass.data`), `finish`
  completes a loaded pass (defaults, checks that need the whole pass);
- reflection (for the plan): `reads` and `writes` name what a pass samples and what it draws into;
- execution (for the runtime): `execute(ctx, run)` runs one frame of the pass through a
  `PassContext` (nauscat/render/execution/passctx.py: draw items, drawing, dispatch, materials, the
  runtime's cameras and lights); GL objects are built lazily there, on first use.
"""
from __future__ import annotations

import os

from ..project import model as m

OUTPUT = "output"

# the tags every pass takes: run mode, scripts, texture/buffer processing, where it draws
COMMON_TAGS = ("mode", "preScript", "testScript", "postScript", "preProcess", "postProcess", "viewport",
               "viewports", "renderTarget", "lights", "materialMaps", "injectionMaps")
# the tags of passes that draw scenes
SCENE_TAGS = ("scenes", "materials")


class PassClass:
    name = ""
    tags: tuple[str, ...] = COMMON_TAGS
    own_tags: dict[str, str] = {}

    def __init__(self, name: str | None = None):
        if name:
            self.name = name

    # ---------------------------------------------------------------- schema
    def declare(self, attrs) -> None:
        """Add the class's own attributes to the PASS attribute set `attrs` (project/registry.AttrSet)."""

    def new_data(self):
        """The class's own parsed fields of a new pass (`Pass.data`), which its tags fill; None: none."""
        return None

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        """Complete a loaded pass; `ctx` is the loader's context (errors, references)."""

    def validate(self, ctx, project: m.Project, p: m.Pass) -> None:
        """Checks that need the whole project, after the names are resolved."""

    # ---------------------------------------------------------------- reflection
    def reads(self, project: m.Project, p: m.Pass) -> list[str]:
        """Every texture the pass may sample, image it may load and buffer it may read
        (over-approximating is safe: it only keeps passes alive)."""
        reads = []
        for mp in p.material_maps:
            reads += material_textures(project, mp.to_material) + material_io(project, mp.to_material)[0]
        for inj in p.injection_maps:
            reads += [t.texture for t in inj.textures] + bindings_io(inj.images, inj.buffers)[0]
            reads += material_textures(project, inj.shader_from)
        return reads

    def writes(self, project: m.Project, p: m.Pass) -> list[str]:
        """The attachments of its render target, or the output; and the images and buffers its
        materials may write."""
        return self.target_writes(project, p) + self.data_writes(project, p)

    @staticmethod
    def target_writes(project: m.Project, p: m.Pass) -> list[str]:
        if not p.render_target:
            return [OUTPUT]
        rt = project.render_target(p.render_target)
        if rt is None:
            return []
        return [a.name for a in rt.colors] + ([rt.depth.name] if rt.depth else [])

    def data_writes(self, project: m.Project, p: m.Pass) -> list[str]:
        """Images and buffers the pass's materials may write (image stores, SSBOs, atomic counters)."""
        out = [w for mp in p.material_maps for w in material_io(project, mp.to_material)[1]]
        out += [w for inj in p.injection_maps for w in bindings_io(inj.images, inj.buffers)[1]]
        return list(dict.fromkeys(out))

    # ---------------------------------------------------------------- execution
    def sources(self, ctx, run, maps: list[m.MaterialMap]) -> list[tuple]:
        """(scene item, material) pairs the pass draws with the material maps that hold now."""
        raise NotImplementedError

    def prepare(self, ctx, run) -> None:
        """Build what the pass needs before its first frame (compiling its programs)."""
        ctx.build_items(run)

    def execute(self, ctx, run) -> None:
        ctx.draw(run)


def material_textures(project: m.Project, qname: str | None) -> list[str]:
    mat = project.material(qname) if qname else None
    return [t.texture for t in mat.textures] if mat else []


def material_io(project: m.Project, qname: str | None) -> tuple[list[str], list[str]]:
    """(read, written) images and buffers of a material: an image by its ACCESS, a buffer (SSBO,
    atomic counters, uniform buffer) both ways."""
    mat = project.material(qname) if qname else None
    return bindings_io(mat.images, mat.buffers) if mat else ([], [])


def bindings_io(images, buffers) -> tuple[list[str], list[str]]:
    reads = [b.texture for b in images if b.values["ACCESS"] != "WRITE_ONLY"] + [b.buffer for b in buffers]
    writes = [b.texture for b in images if b.values["ACCESS"] != "READ_ONLY"]
    writes += [b.buffer for b in buffers if b.kind != "UNIFORM"]
    return reads, writes


class ScenePass(PassClass):
    """A pass that draws its scenes, each object with the material the pass's maps give it."""

    tags = COMMON_TAGS + SCENE_TAGS

    def finish(self, ctx, node, p: m.Pass, pipeline: m.Pipeline) -> None:
        if not p.scenes:
            ctx.err(f"pass '{p.name}' draws no scenes: add <scenes><scene name=../></scenes>", node.loc,
                    demotable=True)

    def reads(self, project: m.Project, p: m.Pass) -> list[str]:
        reads = []
        for scene_name in p.scenes:
            scene = project.scenes.get(scene_name)
            for g in scene.geometries if scene else []:
                name = f"{m.DEFAULT_LIB}::{g.material}"
                reads += material_textures(project, name) + material_io(project, name)[0]
            for b in scene.buffers if scene else []:  # geometry from buffers: a compute pass may fill them
                reads += list(b.attributes.values()) + ([b.index] if b.index else [])
        return reads + super().reads(project, p)

    def data_writes(self, project: m.Project, p: m.Pass) -> list[str]:
        out = []
        for scene_name in p.scenes:
            scene = project.scenes.get(scene_name)
            for g in scene.geometries if scene else []:
                out += material_io(project, f"{m.DEFAULT_LIB}::{g.material}")[1]
        return list(dict.fromkeys(out + super().data_writes(project, p)))

    def sources(self, ctx, run, maps: list[m.MaterialMap]) -> list[tuple]:
        out = [(item, ctx.object_material(run.pass_, item.material, maps))
               for scene_name in run.pass_.scenes for item in ctx.scene_items(scene_name)]
        if not out:
            check_something_drawn(ctx.project, run.pass_)
        return out


def check_something_drawn(project: m.Project, p: m.Pass) -> None:
    """A scene pass that draws nothing because its scenes' models were skipped (missing, unreadable) or
    gave no triangles is refused, located, --lenient too: a run that would end in an image of the clear
    colour alone does not report success. A pass whose scenes name no model at all is left alone."""
    from ..errors import LoadError

    scenes = [project.scenes.get(name) for name in p.scenes]
    missing = [(rel, loc) for s in scenes if s for rel, loc in s.missing]
    if missing:
        rel, loc = missing[0]
        raise LoadError(f"pass '{p.full_name}' has nothing to draw: its scenes' only model file(s) "
                        f"({', '.join(r for r, _ in missing)}) could not be read, so the image would be empty; "
                        "supply the model (or --allow-outside its folder)", loc)
    files = [f for s in scenes if s for f in s.files]
    if files:
        raise LoadError(f"pass '{p.full_name}' has nothing to draw: its scenes' model file(s) "
                        f"({', '.join(os.path.basename(f.path) for f in files)}) hold no triangles nauscat draws "
                        "(see the warnings), so the image would be empty", files[0].loc)
