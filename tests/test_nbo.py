"""Nau3D's binary models (.nbo, nauscat/geometry/nbo.py): the corpus's real terrainwithsky.nbo read
and drawn as Nau3D draws it (test4shadows), files written here by the layout of Nau3D's
CBOLoader::writeScene, and truncated or hostile variants of both, each a located error."""
from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.geometry import load_model
from nauscat.geometry.nbo import load_nbo

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[2] / "shared" / "nau3d-projects"))
SHARED = CORPUS.parent
TERRAIN = SHARED / "models" / "pl3dsecxiv" / "terrainwithsky.nbo"
needs_terrain = pytest.mark.skipif(not TERRAIN.is_file(), reason="shared/models/pl3dsecxiv/terrainwithsky.nbo is not here")


# ------------------------------------------------------------------ a writer, by Nau3D's layout
def s(text: str) -> bytes:
    raw = text.encode()
    return struct.pack("<I", len(raw)) + raw + b"\0"


def u(*values: int) -> bytes:
    return struct.pack(f"<{len(values)}I", *values)


def f(*values: float) -> bytes:
    return struct.pack(f"<{len(values)}f", *values)


def material(name: str, diffuse=(0.6, 0.6, 0.6, 1.0), textures=()) -> bytes:
    slots = list(textures) + ["<no texture>"] * (8 - len(textures))
    return s(name) + f(0, 0, 0, 1) + f(0.5, 0.5, 0.5, 1) + f(*diffuse) + f(0, 0, 0, 1) + f(10.0) + \
        b"".join(s(t) for t in slots)


def vertex_data(arrays: dict[str, np.ndarray]) -> bytes:
    out = u(len(arrays))
    for name, values in arrays.items():
        out += s(name) + u(len(values)) + np.asarray(values, "<f4").tobytes()
    return out + u(0)


def index_data(indices) -> bytes:
    return u(0, len(indices)) + np.asarray(indices, "<u4").tobytes()


TRI = {"position": np.array([[0, 0, 0, 1], [1, 0, 0, 1], [0, 1, 0, 1]], "f4"),
       "normal": np.array([[0, 0, 1, 0]] * 3, "f4"),
       "texCoord0": np.array([[0, 0, 0, 0], [1, 0, 0, 0], [0, 1, 0, 0]], "f4")}
IDENTITY = f(*np.eye(4).reshape(-1))


def scene_object(name: str, renderable: str, body: bytes | None, matrix: bytes = IDENTITY) -> bytes:
    out = s("SimpleObject") + s(name) + s("BoundingBox") + u(3) + f(0, 0, 0, 1, 1, 0, 0.5, 0.5, 0) + matrix
    return out + s(renderable) + (body or b"")


def renderable(groups) -> bytes:
    return s("Mesh") + vertex_data(TRI) + u(len(groups)) + b"".join(s(m) + index_data(i) for m, i in groups)


def small_file() -> bytes:
    """Two materials; object A's triangle in two groups, B sharing A's renderable moved by x += 5, C empty."""
    moved = f(*np.array([[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], float).T.reshape(-1))
    return (u(2) + material("Red", (1, 0, 0, 1), ["tex\\red.png"]) + material("Blue", (0, 0, 1, 1))
            + s("OctreeUnified") + u(3)
            + scene_object("A", "tri", renderable([("Red", [0, 1, 2]), ("Blue", [2, 1, 0]), ("Red", [])]))
            + scene_object("B", "tri", None, moved) + scene_object("C", "NULLOBJECT", None))


def octree_node(children: bytes = b"", count: int = 0, meshes: int = 1) -> bytes:
    body = b""
    for k in range(meshes):
        body += s(f"key{k}") + s(f"m{k}") + f(0, 0, 0, 1, 1, 0) + IDENTITY + s("r") + vertex_data(TRI) + \
            s("Red") + index_data([0, 1, 2])
    return f(*[0.0] * 12) + u(meshes) + body + struct.pack("<iii", count, 0, 0) + children


def octree_file(root: bytes) -> bytes:
    return u(1) + material("Red") + s("OctreeByMatScene") + f(0, 0, 0, 1, 1, 1) + s("oct") + root


def read(data: bytes, name: str = "m.nbo"):
    return load_nbo(os.path.abspath(name), data)


# ------------------------------------------------------------------------------- the real file
@needs_terrain
def test_terrainwithsky_is_read_as_nau3d_lays_it_out():
    warnings: list[str] = []
    meshes, materials = load_model(str(TERRAIN), lambda p, what: Path(p).read_bytes(), warnings=warnings)
    assert warnings == []  # every byte read, to the end of the file
    assert sorted(materials) == ["AguaComposer", "RelvaComposer", "TerrenoAreia"]
    agua = materials["AguaComposer"]
    assert agua.diffuse == pytest.approx((0.6, 0.6, 0.6, 1.0)) and agua.shininess == pytest.approx(0.3)
    # ..\..\..\..\PL3D_Curitiba\Texturas\water.jpg, beside the file (File::GetFullPath), not opened here
    assert agua.diffuse_texture == os.path.abspath(TERRAIN.parent / "../../../../PL3D_Curitiba/Texturas/water.jpg")
    assert [(m.material, len(m.indices)) for m in meshes] == \
        [("AguaComposer", 1536), ("TerrenoAreia", 792), ("RelvaComposer", 7026)]
    assert {m.vertex_count for m in meshes} == {2967}
    assert set(meshes[0].attributes) == {"position", "normal", "texCoord0"}
    lo, hi = meshes[0].bounds()  # the object's stored BoundingBox: min, max, centre
    np.testing.assert_allclose(lo, (-3337.44, -99.8271, -2903.48), rtol=1e-5)
    np.testing.assert_allclose(hi, (3428.28, 305.199, 1551.11), rtol=1e-5)
    n = meshes[0].attributes["normal"]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-3)


@needs_terrain
def test_test4shadows_draws_the_terrain_as_nau3d_does(runtime_factory):
    """Nau3D's own render of test4shadows (shared/nau3d-engine/shot.sh, 1000x1000) shows, down the
    middle column of the large viewport, black sky (y=100), then the cascades' colours: grey (102,102,102)
    at y=400, blue (102,102,240) at y=480, pink (240,102,240) at y=600; the sky is 44.2 % of the
    viewport. nauscat's render matched it to a mean of 0.04/255 per channel there."""
    project = nauscat.load(str(CORPUS / "test4shadows" / "teste1-shadows-4-dephtbuffers.xml"),
                           allow_outside=[str(SHARED / "models")])
    img = runtime_factory(project, size=(1000, 1000)).render(1).read()  # top row first, as the PNG
    assert img.dtype == np.uint8
    rgb = img[..., :3].astype(float)
    for y, colour in ((100, (0, 0, 0)), (400, (102, 102, 102)), (480, (102, 102, 240)), (600, (240, 102, 240))):
        np.testing.assert_allclose(rgb[y, 500], colour, atol=3)
    sky = np.all(rgb[:750] < 3, axis=-1).mean()
    assert sky == pytest.approx(0.4417, abs=0.005)


# ------------------------------------------------------------------------------- written here
def test_objects_groups_shared_renderables_and_transforms():
    meshes, materials = read(small_file())
    assert [(m.name, m.material, list(m.indices)) for m in meshes] == [
        ("A:tri:Red", "Red", [0, 1, 2]), ("A:tri:Blue", "Blue", [2, 1, 0]),
        ("B:tri:Red", "Red", [0, 1, 2]), ("B:tri:Blue", "Blue", [2, 1, 0])]  # the empty group draws nothing
    np.testing.assert_allclose(meshes[0].attributes["position"], TRI["position"])
    np.testing.assert_allclose(meshes[2].attributes["position"][:, 0], [5, 6, 5])  # B's transform, x += 5
    assert meshes[0].attributes["texCoord0"].shape == (3, 2) and meshes[0].attributes["normal"].shape == (3, 3)
    assert materials["Red"].diffuse == (1, 0, 0, 1)
    assert materials["Red"].diffuse_texture == os.path.abspath("tex/red.png")
    assert materials["Blue"].diffuse_texture is None


def test_octree_by_material_scenes():
    two = octree_file(octree_node(octree_node() + octree_node(meshes=2), count=2))
    meshes, _ = read(two)
    assert [m.name for m in meshes] == ["m0:Red", "m0:Red", "m0:Red", "m1:Red"]


def test_trailing_bytes_are_reported():
    warnings: list[str] = []
    load_nbo(os.path.abspath("m.nbo"), small_file() + b"\0" * 7, warnings)
    assert len(warnings) == 1 and "7 byte(s) after the scene's end" in warnings[0]


# ------------------------------------------------------------------ truncated and hostile files
def test_every_truncation_of_a_small_file_is_a_located_error():
    data = small_file()
    for cut in range(len(data)):
        with pytest.raises(LoadError) as info:
            read(data[:cut])
        (d,) = info.value.diagnostics
        assert d.location.path == os.path.abspath("m.nbo")
        assert ("the file ends inside" in d.message or "cannot fit in the" in d.message) and f"of {cut})" in d.message


@needs_terrain
def test_truncations_of_the_real_file_are_located_errors():
    data = TERRAIN.read_bytes()
    for cut in list(range(0, 400, 7)) + list(range(400, len(data), 9973)) + [len(data) - 1]:
        with pytest.raises(LoadError, match="the file ends inside|cannot fit in the"):
            read(data[:cut], str(TERRAIN))


HOSTILE = [
    (u(0xFFFFFFFF), "4294967295 materials cannot fit in the 0 byte(s) left (at byte 0"),
    (u(1) + struct.pack("<I", 0x7FFFFFFF) + b"x" * 200, "is 2147483647 bytes long; Nau3D's limit is 1023"),
    (u(0) + s("X") + u(1) + s("Camera") + bytes(100), "object type 'Camera' is not one Nau3D makes; valid: SimpleObject"),
    (u(0) + s("X") + u(1) + s("SimpleObject") + s("o") + s("BoundingBox") + u(4) + f(*[0] * 28),
     "bounding box has 4 points; a BoundingBox has at most 3"),
    (u(0) + s("X") + u(1) + scene_object("o", "r", s("Mesh") + vertex_data({"colour": TRI["position"]})),
     "vertex attribute 'colour' of renderable 'r' is not one of Nau3D's; valid: position, normal"),
    (u(0) + s("X") + u(1) + scene_object("o", "r", s("Mesh") + vertex_data({"normal": TRI["normal"]})),
     "renderable 'r' has no 'position' array"),
    (u(0) + s("X") + u(1) + scene_object("o", "r", s("Mesh") + vertex_data(
        {"position": TRI["position"], "normal": TRI["normal"][:2]})), "has 3 vertices but 2 'normal' values"),
    (u(0) + s("X") + u(1) + scene_object("o", "r", renderable([("M", [0, 1, 3])])),
     "material group 'M' of renderable 'r' names vertex 3; it has 3"),
    (u(0) + s("X") + u(1) + scene_object("o", "r", renderable([("M", [0, 1])])), "2 indices, not a whole number"),
    (octree_file(octree_node(count=9)), "an octree node has 9 children; valid: 0 to 8"),
    (octree_file(octree_node(count=-1)), "an octree node has -1 children"),
    (u(0) + s("X") + u(1) + s("SimpleObject") + s("o") + s("BoundingBox") + u(0x40000000) + bytes(80),
     "1073741824 object 'o''s bounding box points cannot fit"),
]


@pytest.mark.parametrize("data,phrase", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_files_are_located_errors(data, phrase):
    with pytest.raises(LoadError) as info:
        read(data)
    (d,) = info.value.diagnostics
    assert phrase in d.message and "(at byte " in d.message
    assert d.location.path == os.path.abspath("m.nbo")


def test_an_octree_too_deep_is_refused_before_the_stack_is():
    node = octree_node(meshes=0)
    for _ in range(40):  # each node one child: 40 levels in about 2 KB
        node = octree_node(node, count=1, meshes=0)
    with pytest.raises(LoadError, match="the octree is deeper than 32 levels"):
        read(octree_file(node))


def test_a_huge_vertex_count_allocates_nothing():
    """4 G vertices announced in a 200-byte file: refused by the bytes that are left, before any array."""
    body = s("Mesh") + u(1) + s("position") + u(0xFFFFFFFF)
    with pytest.raises(LoadError, match="4294967295 'position' vertices of renderable 'r' cannot fit"):
        read(u(0) + s("X") + u(1) + scene_object("o", "r", body))


# ----------------------------------------------- a project drawing an .nbo; its textures confined
NBO_PROJECT = """<?xml version="1.0"?>
<project name="N" width="32" height="32">
 <assets>
  <scenes><scene name="S"><file name="m.nbo"/></scene></scenes>
  <viewports><viewport name="V"><CLEAR_COLOR r="0" g="0" b="0" a="1"/></viewport></viewports>
  <cameras><camera name="C"><viewport name="V"/>
   <projection TYPE="ORTHO" LEFT="-2" RIGHT="2" BOTTOM="-2" TOP="2" NEAR="0.1" FAR="10"/>
   <POSITION x="0" y="0" z="5"/><LOOK_AT_POINT x="0" y="0" z="0"/></camera></cameras>
  <lights><light name="Sun"><DIRECTION x="0" y="0" z="-1"/><COLOR r="0.5" g="0.5" b="0.5"/></light></lights>
 </assets>
 <pipelines><pipeline name="p"><pass class="default" name="draw">
  <scenes><scene name="S"/></scenes><camera name="C"/><lights><light name="Sun"/></lights>
 </pass></pipeline></pipelines>
</project>"""
INSIDE_TRI = (13, 18)  # (row, column) of the triangle's centroid (1/3, 1/3) in the 32x32 view of [-2, 2]^2


def nbo_project(write_files, texture: str, **kw):
    data = u(1) + material("T", (1, 1, 1, 1), [texture]) + s("OctreeUnified") + u(1) + \
        scene_object("o", "tri", renderable([("T", [0, 1, 2])]))
    root = write_files({"p.xml": NBO_PROJECT})
    (root / "m.nbo").write_bytes(data)
    return root


def blue_png(path: Path) -> None:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.new("RGBA", (2, 2), (0, 0, 255, 255)).save(path)


def test_an_nbo_material_texture_inside_the_project_is_drawn(write_files, runtime_factory):
    root = nbo_project(write_files, "tex\\blue.png")  # Nau3D writes Windows paths
    blue_png(root / "tex" / "blue.png")
    r, g, b = runtime_factory(nauscat.load(str(root / "p.xml"))).render().read()[INSIDE_TRI][:3].astype(int)
    # Nau3D's default material: (white diffuse x light 0.5 x N.L 1 + its fixed 0.3) times the blue texel
    assert (r, g, b) == (0, 0, 204)


def test_an_nbo_material_texture_outside_the_project_follows_the_folder_rule(write_files, runtime_factory, tmp_path):
    root = nbo_project(write_files, "..\\elsewhere\\blue.png")
    outside = root.parent / "elsewhere"
    blue_png(outside / "blue.png")
    with pytest.raises(LoadError) as info:  # strict: a file outside the project's folder is refused
        runtime_factory(nauscat.load(str(root / "p.xml"), strict=True)).render()
    assert "outside the project's folder" in info.value.diagnostics[0].message
    allowed = nauscat.load(str(root / "p.xml"), allow_outside=[str(outside)])
    assert runtime_factory(allowed).render().read()[INSIDE_TRI][2] == 204  # allowed, it is read


def test_an_nbo_naming_a_missing_texture_is_drawn_white_with_a_warning(write_files, runtime_factory):
    root = nbo_project(write_files, "tex\\none.png")
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    r, g, b = rt.render().read()[INSIDE_TRI][:3].astype(int)
    assert (r, g, b) == (204, 204, 204)  # the neutral white texture: as without one (0.5 + 0.3 of white)
    (w,) = [d for d in rt.diagnostics if "none.png" in d.message]
    assert w.severity == "warning" and "diffuse texture of material 'T'" in w.message


@needs_terrain
def test_random_corruptions_of_the_real_file_load_or_are_located_errors():
    """300 copies of terrainwithsky.nbo, each with 1 to 8 bytes overwritten at random (seeded; one in
    four in its first 400 bytes, where the counts and names are): every one is read or refused with a
    LoadError, never another exception."""
    data = TERRAIN.read_bytes()
    rng = np.random.default_rng(23)
    outcomes = {"read": 0, "refused": 0}
    for _ in range(300):
        bad = bytearray(data)
        for _ in range(int(rng.integers(1, 9))):
            at = int(rng.integers(0, 400)) if rng.random() < 0.25 else int(rng.integers(0, len(data)))
            bad[at] = int(rng.integers(0, 256))
        try:
            read(bytes(bad), str(TERRAIN))
            outcomes["read"] += 1
        except LoadError as exc:
            assert "(at byte " in exc.diagnostics[0].message
            outcomes["refused"] += 1
    assert outcomes["read"] > 0 and outcomes["refused"] > 0  # both kinds of corruption were met
