"""Materials as a pass draws them: the project's, or the runtime's own — a model's MTL material made
from `__nauDefault`, an injection map's clone, a quad's `__Quad` showing a texture. The runtime's own
materials and the textures they name live here, never in the loaded project (nau3d-format.md §4.9:
material and injection maps)."""
from __future__ import annotations

from ...errors import Location
from ...project import model as m


class Materials:
    def __init__(self, project: m.Project):
        self.project = project
        self.own: dict[str, m.MaterialDef] = {}  # runtime-made materials by qualified name
        self.textures: dict[str, m.TextureDef] = {}  # textures those name (a model's map_Kd)
        self.mtl: dict[str, object] = {}  # MTL materials of loaded models, by name

    def get(self, qname: str) -> m.MaterialDef | None:
        mat = self.own.get(qname)
        return mat if mat is not None else self.project.material(qname)

    def texture(self, qname: str) -> m.TextureDef | None:
        tex = self.textures.get(qname)
        return tex if tex is not None else self.project.texture(qname)

    def object_material(self, name: str) -> m.MaterialDef:
        """A default-library material: defined, or made from a model's MTL as a copy of __nauDefault."""
        qname = f"{m.DEFAULT_LIB}::{name}"
        mat = self.get(qname)
        if mat is not None:
            return mat
        mat = self.project.material(f"{m.DEFAULT_LIB}::__nauDefault").clone(qname)
        mtl = self.mtl.get(name)
        if mtl is not None:
            mat.color.update({"AMBIENT": tuple(mtl.ambient), "DIFFUSE": tuple(mtl.diffuse),
                              "SPECULAR": tuple(mtl.specular), "EMISSION": tuple(mtl.emission),
                              "SHININESS": float(mtl.shininess)})
            diffuse = "map_Kd" if (mtl.source or "").lower().endswith((".mtl", ".obj")) else "diffuse texture"
            maps = ([(0, diffuse, mtl.diffuse_texture)] if mtl.diffuse_texture else []) + \
                [(unit, {1: "height map", 2: "normal map"}.get(unit, f"unit {unit}"), path)
                 for unit, path in sorted(mtl.extra_textures.items())]
            bindings = []
            for unit, label, path in maps:
                # a model's texture: missing or unreadable, it is a warning and a neutral white texture
                tex_name = f"{m.DEFAULT_LIB}::{name}::{'map_Kd' if unit == 0 else f'unit{unit}'}"
                named_by = f"{mtl.source} ({label} of material '{name}')" if mtl.source else None
                where = Location(path_override=mtl.source) if mtl.source else None
                self.textures[tex_name] = m.TextureDef(tex_name, "TEXTURE", {}, where, [], filename=path,
                                                       mipmap=True, fallback="model", named_by=named_by)
                bindings.append(m.TextureBinding(unit, tex_name, {"MIN_FILTER": "LINEAR_MIPMAP_LINEAR"}, None))
            if bindings:
                mat.textures = bindings
        self.own[qname] = mat
        return mat

    def for_object(self, p: m.Pass, name: str, maps: list[m.MaterialMap]) -> m.MaterialDef:
        """The material an object of material `name` is drawn with in pass `p`: the last material
        map that matches, else its own material with the pass's injection maps applied."""
        mapped = None
        for mp in maps:
            if mp.matches(name):
                mapped = mp.to_material
        if mapped is not None:
            return self.get(mapped)
        own = self.object_material(name)
        injection = None
        for inj in p.injection_maps:
            if inj.matches(name):
                injection = inj
        if injection is None:
            return own
        qname = f"{p.full_name}::{name}"
        made = self.own.get(qname)
        if made is not None:
            return made
        mat = own.clone(qname)
        if injection.shader_from:
            src = self.get(injection.shader_from)
            mat.shader, mat.values = src.shader, list(src.values)
        if injection.state:
            mat.state = injection.state
        if injection.color_from:
            src = self.get(injection.color_from)
            for part in injection.color_parts:
                mat.color[part] = src.color[part]
        if injection.textures:
            units = {t.unit for t in injection.textures}
            mat.textures = [t for t in mat.textures if t.unit not in units] + list(injection.textures)
        if injection.images:
            units = {b.unit for b in injection.images}
            mat.images = [b for b in mat.images if b.unit not in units] + list(injection.images)
        if injection.buffers:
            points = {(b.kind, b.point) for b in injection.buffers}
            mat.buffers = [b for b in mat.buffers if (b.kind, b.point) not in points] + list(injection.buffers)
        self.own[qname] = mat
        return mat
