"""nauscat's projects as Nau3D projects: `validate --nau3d` lists what Nau3D does not read, located, and
`export --nau3d` writes a project without any of it that nauscat renders to the same pixels. (That
Nau3D itself renders the export to nauscat's pixels is measured by bench/nau3d_port.py: Nau3D is not
installed where the tests run.)"""
from __future__ import annotations

import collections
import re
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.cli import main
from nauscat.nau3d.constructs import find_constructs
from nauscat.nau3d.export import export_nau3d

REPO = Path(__file__).resolve().parents[1]
PROJECTS = REPO / "projects"

# every shipped project's nauscat extensions of the kinds the text cannot count, by kind (measured once,
# each checked by hand against the files); sweep=, cameraOutside=/Inside= and size="output" are counted in
# the files' text by the test itself
EXTENSIONS = {
    "demo/earth.xml": {"include": 1},
    "earth-from-space/bruneton.xml": {"height-one": 1, "include": 31, "quad-camera": 1, "quad-light": 1},
    "earth-from-space/fixed.xml": {"include": 6},
    "earth-from-space/gpugems-stars.xml": {"include": 13},
    "earth-from-space/gpugems.xml": {"include": 13},
    "earth-from-space/hillaire.xml": {"include": 13, "quad-camera": 5, "quad-light": 2},
    "earth-from-space/nau.xml": {"include": 6},
    "earth-from-space/reference.xml": {"include": 2, "quad-camera": 3, "quad-light": 1},
    "earth-from-space/unity-perpixel.xml": {"include": 8},
    "earth-from-space/unity.xml": {"include": 16},
    "sunrise/bruneton.xml": {"height-one": 1, "include": 31, "quad-camera": 1, "quad-light": 1},
    "sunrise/fixed.xml": {"include": 6},
    "sunrise/gpugems-stars.xml": {"include": 13},
    "sunrise/gpugems.xml": {"include": 13},
    "sunrise/hillaire.xml": {"include": 13, "quad-camera": 5, "quad-light": 2},
    "sunrise/reference.xml": {"include": 2, "quad-camera": 3, "quad-light": 1},
    "sunrise/unity-perpixel.xml": {"include": 8},
    "sunrise/unity-r10.xml": {"include": 16},
    "sunrise/unity.xml": {"include": 16},
}


def test_every_shipped_project_is_listed():
    assert sorted(EXTENSIONS) == sorted(str(p.relative_to(PROJECTS)) for p in PROJECTS.glob("*/*.xml"))


@pytest.mark.parametrize("name", sorted(EXTENSIONS))
def test_validate_nau3d_lists_exactly_the_projects_extensions(name):
    project = nauscat.load(str(PROJECTS / name))
    found = find_constructs(project)
    xml = (PROJECTS / name).read_text()
    mlibs = "".join(Path(lib.path).read_text() for lib in project.libraries.values() if lib.path.startswith(str(PROJECTS)))
    texts = {"sweep": len(re.findall(r"\bsweep(?:Group)?=", xml)),
             "camera-side": len(re.findall(r"\bcamera(?:Outside|Inside)=", xml)),
             "size-output": len(re.findall(r'\bsize="output"', mlibs)),
             "rt-size": len(re.findall(r'<valueof[^>]*type="RENDER_TARGET"[^>]*component="SIZE"', mlibs))}
    expected = {**EXTENSIONS[name], **{k: n for k, n in texts.items() if n}}
    assert dict(collections.Counter(c.kind for c in found)) == expected
    for c in found:  # each located where it is written
        line = Path(c.location.path).read_text().splitlines()[c.location.line_col[0] - 1]
        assert line[c.location.line_col[1] - 1:].startswith(
            {"sweep": "sweep", "camera-side": "camera", "size-output": "size", "include": "#include",
             "height-one": "height", "rt-size": "component", "quad-camera": "valueof",
             "quad-light": "valueof"}[c.kind]), (c, line)


def test_validate_nau3d_on_the_nau_port(capsys):
    assert main(["validate", "--nau3d", str(PROJECTS / "earth-from-space" / "nau.xml")]) == 0
    captured = capsys.readouterr()
    err = captured.err
    assert "Nau3D does not read 18 construct(s): 10 sweep, 2 size-output, 6 include" in captured.out
    lines = [line for line in err.splitlines() if "not Nau3D" in line]
    assert len(lines) == 18
    where = [re.match(r"(.+?):(\d+):(\d+): warning: not Nau3D \(([\w-]+)\)", line).groups() for line in lines]
    assert [(Path(p).name, int(ln), int(col), kind) for p, ln, col, kind in where if kind != "sweep"] == [
        ("nau.mlib", 7, 33, "size-output"), ("nau.mlib", 15, 30, "size-output"),
        ("SkyFromSpace.vert", 3, 1, "include"), ("SkyFromSpace.frag", 3, 1, "include"),
        ("SkyFromSpace.vert", 4, 1, "include"), ("SkyFromSpace.vert", 6, 1, "include"),
        ("SkyFromSpace.frag", 3, 1, "include"), ("SkyFromSpace.frag", 4, 1, "include")]
    assert "No images are attached to the framebuffer" in lines[10]


def test_frame_modes_after_the_first_pipeline_of_a_run_all_sequence(write_files):
    pass_ = '<pass class="quad" name="{n}"><mode value="{m}" /><material name="__Quad" fromLibrary="__nau_material_lib" /></pass>'
    root = write_files({"p.xml": f"""
        <project name="p">
          <pipelines mode="RUN_ALL">
            <pipeline name="a" frameCount="2">{pass_.format(n="a1", m="RUN_ONCE")}</pipeline>
            <pipeline name="b" frameCount="2">{pass_.format(n="b1", m="RUN_ONCE")}{pass_.format(n="b2", m="RUN_ALWAYS")}
              {pass_.format(n="b3", m="RUN_EVEN")}</pipeline>
          </pipelines>
        </project>"""})
    found = find_constructs(nauscat.load(str(root / "p.xml")))
    # pipeline a starts at frame 0 in both engines; b's RUN_ONCE and RUN_EVEN count on Nau3D's one FRAME_COUNT
    assert [(c.kind, c.location.line_col[0]) for c in found] == [("frame-count", 4), ("frame-count", 5)]


def _render(runtime_factory, path: Path, pipeline: str, size=(64, 64)) -> np.ndarray:
    rt = runtime_factory(nauscat.load(str(path)), size=size, pipeline=pipeline)
    rt.render()
    return rt.read()[..., :3]


@pytest.mark.parametrize("name, pipeline", [("earth-from-space/nau.xml", "globe"), ("earth-from-space/unity.xml", "globe"),
                                            ("sunrise/gpugems.xml", "rising")])
def test_the_export_has_no_extension_left_and_renders_the_same(runtime_factory, tmp_path, name, pipeline):
    project = nauscat.load(str(PROJECTS / name))
    target, notes = export_nau3d(project, str(tmp_path / "out"), size=(64, 64), pipeline=pipeline)
    exported = nauscat.load(target)
    assert find_constructs(exported) == []
    assert exported.active_pipeline == pipeline and (exported.width, exported.height) == (64, 64)
    for lib in exported.libraries.values():
        for rt in lib.render_targets.values():
            assert not rt.follows_output and rt.size == (64, 64)
            assert rt.depth is None or rt.depth.internal_format == "DEPTH_COMPONENT32F"
    assert not any(re.search(r"^\s*#\s*include", f.read_text(), re.M) for f in (tmp_path / "out" / "shaders").iterdir())
    assert sum("<SIZE" in n.message for n in notes) == sum(rt.follows_output for lib in project.libraries.values()
                                                            for rt in lib.render_targets.values())
    original = _render(runtime_factory, PROJECTS / name, pipeline)
    again = _render(runtime_factory, Path(target), pipeline)
    assert np.array_equal(original, again)


def test_the_export_keeps_the_maps_that_hold_for_each_pass_camera(tmp_path):
    """The camera is outside the atmosphere in earth-from-space and inside it at sunrise: the export
    keeps the FromSpace shaders' maps in the one and the FromAtmosphere ones in the other."""
    kept = {}
    for scene in ("earth-from-space", "sunrise"):
        target, _ = export_nau3d(nauscat.load(str(PROJECTS / scene / "unity.xml")), str(tmp_path / scene))
        exported = nauscat.load(target)
        kept[scene] = {mp.to_material.split("::")[1] for pl in exported.pipelines for p in pl.passes
                       for mp in p.material_maps}
        assert all(mp.condition is None for pl in exported.pipelines for p in pl.passes for mp in p.material_maps)
    assert {"GroundFromSpace", "SkyFromSpace"} <= kept["earth-from-space"]
    assert not {"GroundFromAtmosphere", "SkyFromAtmosphere"} & kept["earth-from-space"]
    assert {"GroundFromAtmosphere", "SkyFromAtmosphere"} <= kept["sunrise"]
    assert not {"GroundFromSpace", "SkyFromSpace"} & kept["sunrise"]


def test_export_writes_height_two_for_a_target_one_texel_tall(tmp_path):
    target, notes = export_nau3d(nauscat.load(str(PROJECTS / "sunrise" / "bruneton.xml")), str(tmp_path / "b"))
    exported = nauscat.load(target)
    assert exported.libraries["Bruneton"].render_targets["groundLightRT"].size == (256, 2)
    assert find_constructs(exported) == []


@pytest.mark.parametrize("name, sizes", [
    ("earth-from-space/hillaire.xml", {"transmittanceRT": (128, 32), "multipleScatteringRT": (32, 32),
                                       "skyViewRT": (48, 32), "groundRT": (64, 64)}),
    ("sunrise/bruneton.xml", {"transmittanceRT": (128, 32), "groundLightRT": (256, 2)})])
def test_export_feeds_render_target_sizes_from_attributes(runtime_factory, tmp_path, name, sizes):
    """Nau3D gives a uniform fed from RENDER_TARGET SIZE (0, 0) (its getProp reads UIVEC2 from the UIVEC3
    table): the export feeds it from RENDERER IVEC2 attributes, the sizes of the targets as exported
    (size="output" at the export's size, height 1 as 2), and nauscat draws the export as the original."""
    project = nauscat.load(str(PROJECTS / name))
    pipeline = project.active_pipeline
    target, notes = export_nau3d(project, str(tmp_path / "out"), size=(64, 64))
    exported = nauscat.load(target)
    values = [v for lib in exported.libraries.values() for mat in lib.materials.values() for v in mat.values]
    assert not [v for v in values if v.type == "RENDER_TARGET"]
    lib = Path(name).stem.capitalize()
    renderer = exported.registry["RENDERER"].defaults()
    for rt, size in sizes.items():
        assert tuple(renderer[f"nauscatSize_{lib}_{rt}"]) == size
    fed = [v for v in values if v.component.startswith("nauscatSize_")]
    assert len(fed) == len(re.findall(r'component="SIZE"', "".join(Path(lib.path).read_text()
                                                                   for lib in project.libraries.values())))
    assert all(v.type == "RENDERER" and v.dtype == "IVEC2" for v in fed)
    assert np.array_equal(_render(runtime_factory, PROJECTS / name, pipeline),
                          _render(runtime_factory, Path(target), pipeline))


@pytest.mark.parametrize("scene, camera, light", [("earth-from-space", "Globe", "Sun"), ("sunrise", "Ground", "SunRising")])
def test_export_sets_the_camera_and_names_the_light_of_a_quad_pass(runtime_factory, tmp_path, scene, camera, light):
    """Nau3D's quad pass sets no camera or lights: the export puts a default pass with the quad pass's
    camera before it (drawing an empty scene) and names the light its material reads in the pipeline
    Nau3D runs; nauscat draws the export as the original, and validate --nau3d finds nothing left."""
    project = nauscat.load(str(PROJECTS / scene / "reference.xml"))
    target, notes = export_nau3d(project, str(tmp_path / "out"), size=(48, 48))
    exported = nauscat.load(target)
    assert find_constructs(exported) == []
    passes = exported.get_pipeline(project.active_pipeline).passes
    assert [(p.pass_class, p.camera, p.scenes) for p in passes[:2]] == [
        ("default", camera, ("nauscat (empty)",)), ("quad", camera, ())]
    assert not exported.scenes["nauscat (empty)"].geometries
    lights = [v for v in exported.material("Reference::reference").values if v.type == "LIGHT"]
    assert [(v.context, v.id) for v in lights] == [(light, 0)]
    assert sum("sets camera" in n.message for n in notes) == len(exported.pipelines)
    assert np.array_equal(_render(runtime_factory, PROJECTS / scene / "reference.xml", project.active_pipeline, (48, 48)),
                          _render(runtime_factory, Path(target), project.active_pipeline, (48, 48)))


def test_export_refuses_what_it_cannot_carry_located(write_files, capsys):
    root = write_files({"p.xml": """
        <project name="p">
          <assets><scenes><scene name="s"><file name="model.obj" /></scene></scenes></assets>
          <pipelines><pipeline name="a"><pass class="quad" name="q">
            <material name="__Quad" fromLibrary="__nau_material_lib" /></pass></pipeline></pipelines>
        </project>""", "model.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"})
    assert main(["export", "--nau3d", str(root / "p.xml"), "-o", str(root / "out")]) == 2
    err = capsys.readouterr().err
    assert re.search(r"p\.xml:2:1: error: export --nau3d does not carry a model file \('model\.obj'\)", err), err


def test_export_needs_well_formed_xml(write_files, capsys):
    root = write_files({"p.xml": """
        <project name="p"> <!-- a -- b -->
          <pipelines><pipeline name="a"><pass class="quad" name="q">
            <material name="__Quad" fromLibrary="__nau_material_lib" /></pass></pipeline></pipelines>
        </project>"""})
    assert main(["validate", str(root / "p.xml")]) == 0  # nauscat (and Nau3D's TinyXML) read it
    assert main(["export", "--nau3d", str(root / "p.xml"), "-o", str(root / "out")]) == 2
    err = capsys.readouterr().err
    assert re.search(r"p\.xml:1:\d+: error: export writes the project's XML again and needs it well-formed: "
                     "Double hyphen within comment", err), err
