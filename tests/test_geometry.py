"""Geometry floor: primitives, Mesh transforms and the OBJ/MTL loader (no GL needed)."""
from __future__ import annotations

import os
import time

import numpy as np
import pytest

from nauscat.errors import LoadError
from nauscat.geometry import (
    DEFAULT_OBJ_MATERIAL, Mesh, axis, box, grid, load_mtl, load_obj, sphere, square,
    unitize_meshes,
)


def triangles(mesh: Mesh) -> np.ndarray:
    """(T, 3, 3) corner positions."""
    return mesh.attributes["position"][:, :3][mesh.indices.reshape(-1, 3).astype(np.int64)]


def check_outward_winding(mesh: Mesh, outward) -> int:
    """Assert every non-degenerate triangle's CCW normal points along `outward(centroid)`."""
    tri = triangles(mesh).astype(np.float64)
    face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area2 = np.linalg.norm(face_n, axis=1)
    ok = area2 > 1e-9
    dots = np.sum(face_n[ok] * outward(tri[ok].mean(axis=1)), axis=1)
    assert (dots > 0).all()
    return int(ok.sum())


def check_layout(mesh: Mesh) -> None:
    a = mesh.attributes
    n = len(a["position"])
    assert a["position"].dtype == np.float32 and a["position"].shape == (n, 4)
    assert np.all(a["position"][:, 3] == 1.0)
    assert a["normal"].dtype == np.float32 and a["normal"].shape == (n, 3)
    assert a["texCoord0"].dtype == np.float32 and a["texCoord0"].shape == (n, 2)
    if "tangent" in a:
        assert a["tangent"].shape == (n, 4)
    assert mesh.indices.dtype == np.uint32 and mesh.indices.max() < n


# ---------------------------------------------------------------- primitives

def test_box():
    b = box()
    check_layout(b)
    assert b.material == "__Light Grey" and b.primitive == "TRIANGLES"
    assert b.vertex_count == 24 and len(b.indices) == 36
    lo, hi = b.bounds()
    assert np.array_equal(lo, [-1, -1, -1]) and np.array_equal(hi, [1, 1, 1])
    pos, nrm = b.attributes["position"][:, :3], b.attributes["normal"]
    # Flat face normals: each vertex lies on the face its normal names.
    assert np.allclose(np.sum(pos * nrm, axis=1), 1.0)
    assert sorted(map(tuple, np.unique(nrm, axis=0))) == sorted(
        map(tuple, np.vstack([np.eye(3), -np.eye(3)])))
    uv = b.attributes["texCoord0"]
    assert uv.min() == 0.0 and uv.max() == 1.0
    # Each face's 4 vertices cover the four uv corners.
    for face in range(6):
        assert {tuple(x) for x in uv[4 * face:4 * face + 4]} == {(0, 0), (1, 0), (0, 1), (1, 1)}
    assert check_outward_winding(b, lambda c: c) == 12
    tan = b.attributes["tangent"]
    assert np.allclose(np.sum(tan[:, :3] * nrm, axis=1), 0.0)
    assert box("red").material == "red"


def test_square():
    s = square()
    check_layout(s)
    assert s.vertex_count == 4 and len(s.indices) == 6
    assert np.all(s.attributes["position"][:, 1] == 0.0)
    assert np.array_equal(s.attributes["normal"], np.tile([0, 1, 0], (4, 1)))
    lo, hi = s.bounds()
    assert np.array_equal(lo, [-1, 0, -1]) and np.array_equal(hi, [1, 0, 1])
    uv = s.attributes["texCoord0"]
    assert uv.min() == 0.0 and uv.max() == 1.0
    assert check_outward_winding(s, lambda c: np.tile([0.0, 1.0, 0.0], (len(c), 1))) == 2


@pytest.mark.parametrize("slices,stacks", [(10, 10), (3, 2), (16, 7)])
def test_sphere(slices, stacks):
    # Nau3D's sphere.cpp: SLICES x STACKS quads on a (STACKS + 1) x (SLICES + 1) vertex grid
    s = sphere(slices, stacks)
    check_layout(s)
    pos = s.attributes["position"][:, :3]
    cols, rows = slices + 1, stacks + 1
    assert s.vertex_count == cols * rows
    assert len(s.indices) == slices * stacks * 6
    assert np.allclose(np.linalg.norm(pos, axis=1), 1.0, atol=1e-6)
    assert np.allclose(s.attributes["normal"], pos, atol=1e-6)
    uv = s.attributes["texCoord0"].reshape(rows, cols, 2)
    assert np.allclose(uv[0, :, 0], np.arange(cols) / slices)
    assert np.allclose(uv[:, 0, 1], np.arange(rows) / stacks)
    assert uv.min() == 0.0 and uv.max() == 1.0
    grid_pos = pos.reshape(rows, cols, 3)
    assert np.allclose(grid_pos[:, 0], grid_pos[:, -1], atol=1e-6)  # seam duplicated
    assert np.allclose(grid_pos[0], [0, -1, 0], atol=1e-6) and np.allclose(grid_pos[-1], [0, 1, 0], atol=1e-6)
    # the equator ring (when there is one) is SLICES equal steps of longitude from +Z towards +X
    if stacks % 2 == 0:
        ring = grid_pos[stacks // 2]
        angles = np.arctan2(ring[:, 0], ring[:, 2]) % (2 * np.pi)
        assert np.allclose(angles[:-1], 2 * np.pi * np.arange(slices) / slices, atol=1e-6)
    assert check_outward_winding(s, lambda c: c) > 0


def test_sphere_quads_are_cut_along_nau3ds_diagonal():
    # sphere.cpp's index loop: (i, j) (i, j+1) (i+1, j), then (i, j+1) (i+1, j+1) (i+1, j); per-vertex
    # colours interpolate over these triangles, so the other diagonal shows other facets (the limb view
    # differed from Nau3D's by 1.2 levels on average, 2 % of pixels > 24 levels, before this)
    s = sphere(4, 3)
    cols = 5
    tris = np.asarray(s.indices).reshape(-1, 3)
    assert tris[0].tolist() == [0, 1, cols] and tris[1].tolist() == [1, cols + 1, cols]
    i, j = 1, 2  # any quad: the same pattern
    k = 2 * (i * 4 + j)
    a = i * cols + j
    assert tris[k].tolist() == [a, a + 1, a + cols] and tris[k + 1].tolist() == [a + 1, a + cols + 1, a + cols]


def test_sphere_and_grid_validation():
    for bad in [dict(slices=2), dict(stacks=1), dict(slices=4.5), dict(slices="x")]:
        with pytest.raises(ValueError, match="sphere"):
            sphere(**bad)
    for bad in [dict(divisions=0), dict(length=0.0), dict(length=-1), dict(length=float("nan"))]:
        with pytest.raises(ValueError, match="grid"):
            grid(**bad)
    assert sphere(5.0, 3.0).vertex_count == 24  # integral floats from XML are fine


def test_grid():
    g = grid(4, 3.0)
    check_layout(g)
    assert g.vertex_count == 25 and len(g.indices) == 4 * 4 * 6
    lo, hi = g.bounds()
    assert np.allclose(hi - lo, [3.0, 0.0, 3.0]) and np.allclose(lo + hi, 0.0)
    assert np.all(g.attributes["normal"] == [0, 1, 0])
    assert check_outward_winding(g, lambda c: np.tile([0.0, 1.0, 0.0], (len(c), 1))) == 32
    xs = np.unique(g.attributes["position"][:, 0])
    assert np.allclose(xs, np.linspace(-1.5, 1.5, 5))


def test_axis():
    a = axis()
    assert a.primitive == "LINES"
    pos, col = a.attributes["position"], a.attributes["color"]
    assert pos.shape == (6, 4) and col.shape == (6, 4)
    lines = pos[a.indices.astype(int)].reshape(3, 2, 4)
    for k in range(3):
        assert np.array_equal(lines[k, 0, :3], [0, 0, 0])
        assert np.array_equal(lines[k, 1, :3], np.eye(3)[k])
        assert np.array_equal(col[a.indices[2 * k]], [*np.eye(3)[k], 1])


# ---------------------------------------------------------------- Mesh.transformed

def test_transformed_scale_and_translate():
    m = np.diag([2.0, 1.0, 1.0, 1.0])
    m[:3, 3] = [5, 0, 0]
    original = sphere(12, 8)
    s = original.transformed(m)
    lo0, hi0 = original.bounds()
    lo, hi = s.bounds()
    assert np.allclose(lo, lo0 * [2, 1, 1] + [5, 0, 0], atol=1e-5)
    assert np.allclose(hi, hi0 * [2, 1, 1] + [5, 0, 0], atol=1e-5)
    assert np.allclose(hi[0] - lo[0], 2 * (hi0[0] - lo0[0]), atol=1e-5)
    n = s.attributes["normal"]
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-5)
    # Inverse-transpose: on the stretched ellipsoid the normal is grad((x-5)^2/4 + y^2 + z^2).
    p = s.attributes["position"][:, :3].astype(np.float64)
    grad = np.stack([(p[:, 0] - 5) / 4, p[:, 1], p[:, 2]], axis=1)
    grad /= np.linalg.norm(grad, axis=1, keepdims=True)
    assert np.allclose(n, grad, atol=1e-4)
    assert np.all(s.attributes["position"][:, 3] == 1.0)


def test_transformed_mirror_keeps_outward_winding():
    b = box().transformed(np.diag([-1.0, 1.0, 1.0, 1.0]))
    assert check_outward_winding(b, lambda c: c) == 12
    assert np.allclose(np.sum(b.attributes["position"][:, :3] * b.attributes["normal"], axis=1), 1.0)


# ---------------------------------------------------------------- OBJ / MTL

def write(path, text):
    path.write_text(text, encoding="utf-8")
    return str(path)


MTL = """# two materials
newmtl red
Ka 0.1 0 0
Kd 1 0 0
Ks 0.5 0.5 0.5
Ns 32
d 0.5
map_Kd -s 1 1 1 textures\\bricks.png

newmtl blue
Kd 0 0 1
Tr 0.25
Ke 0.2
"""

OBJ = """mtllib two.mtl
o thing
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 2 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
usemtl blue
f -5 -2 -1
g second
usemtl red
f 2//1 5//1 6//1
f 2 6 3
"""


def test_obj_materials_groups_and_indices(tmp_path):
    write(tmp_path / "two.mtl", MTL)
    meshes, mats = load_obj(write(tmp_path / "m.obj", OBJ))
    assert [m.name for m in meshes] == ["red", "blue"]
    assert [m.material for m in meshes] == ["red", "blue"]
    red, blue = meshes
    check_layout(red)
    check_layout(blue)
    assert len(red.indices) // 3 == 4  # quad (2) + two triangles, merged across usemtl blocks
    assert len(blue.indices) // 3 == 1
    # Negative indices: -5,-2,-1 with 6 vertices are vertices 2, 5, 6.
    assert np.array_equal(triangles(blue)[0], [[1, 0, 0], [2, 0, 0], [2, 1, 0]])
    # The quad's four corners with their texcoords survive de-duplication.
    corners = np.hstack([red.attributes["position"][:, :3], red.attributes["texCoord0"]])
    for row in ([0, 0, 0, 0, 0], [1, 0, 0, 1, 0], [1, 1, 0, 1, 1], [0, 1, 0, 0, 1]):
        assert (corners == row).all(axis=1).any()
    # Distinct (v, vt, vn) triples: 4 quad corners + 2//1, 5//1, 6//1 + 2, 6, 3 without vt/vn.
    assert red.vertex_count == 10
    assert np.allclose(red.attributes["normal"], [0, 0, 1])
    r, b = mats["red"], mats["blue"]
    assert r.ambient == (0.1, 0.0, 0.0, 1.0)
    assert r.diffuse == (1.0, 0.0, 0.0, 0.5)
    assert r.specular == (0.5, 0.5, 0.5, 1.0) and r.shininess == 32.0
    assert r.diffuse_texture == os.path.join(str(tmp_path), "textures/bricks.png")
    assert b.diffuse == (0.0, 0.0, 1.0, 0.75)
    assert b.emission == (0.2, 0.2, 0.2, 1.0)
    assert b.ambient == (0.2, 0.2, 0.2, 1.0) and b.diffuse_texture is None
    # Winding is preserved: the +Z facing quads stay CCW seen from +Z.
    for m in meshes:
        check_outward_winding(m, lambda c: np.tile([0.0, 0.0, 1.0], (len(c), 1)))


def test_obj_default_material_missing_mtl_and_computed_normals(tmp_path):
    warnings: list[str] = []
    path = write(tmp_path / "q.obj", "mtllib nowhere.mtl\nv 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\n")
    meshes, mats = load_obj(path, warnings=warnings)
    assert len(meshes) == 1
    (q,) = meshes
    assert q.material == DEFAULT_OBJ_MATERIAL == "DefaultOBJMaterial"
    assert mats[DEFAULT_OBJ_MATERIAL].diffuse == (0.8, 0.8, 0.8, 1.0)
    assert q.vertex_count == 4 and len(q.indices) == 6
    assert np.allclose(q.attributes["normal"], [0, 0, 1])
    assert np.all(q.attributes["texCoord0"] == 0.0)
    assert "tangent" not in q.attributes
    assert any("nowhere.mtl" in w and str(tmp_path) in w for w in warnings)


def test_obj_ngon_fan_and_smooth_normals(tmp_path):
    # A pentagon fans into 3 triangles; a "roof" of two equal quads shares a ridge whose
    # normal, weighted by whole-face area, points straight up.
    text = ("v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n"
            "v 0 0 5\nv 1 1 5\nv 2 0 5\nv 0 0 6\nv 1 1 6\nv 2 0 6\n"
            "f 6 9 10 7\nf 7 10 11 8\n")
    (m,), _ = load_obj(write(tmp_path / "n.obj", text))
    assert len(m.indices) // 3 == 3 + 4
    pos, nrm = m.attributes["position"][:, :3], m.attributes["normal"]
    flat = pos[:, 2] == 0
    assert np.allclose(nrm[flat], [0, 0, 1])
    ridge = np.all(np.isclose(pos[:, :2], [1, 1]), axis=1)
    assert ridge.sum() == 2 and np.allclose(nrm[ridge], [0, 1, 0], atol=1e-6)


def test_obj_tangents_follow_texture_u(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n"
    (m,), _ = load_obj(write(tmp_path / "t.obj", text))
    assert np.allclose(m.attributes["tangent"], [1, 0, 0, 1])


def test_unitize(tmp_path):
    text = "v 1 2 3\nv 5 2 3\nv 5 3 3\nf 1 2 3\nusemtl other\nv 1 2 4\nf 1 3 4\n"
    path = write(tmp_path / "u.obj", text)
    meshes, _ = load_obj(path, unitize=True)
    assert len(meshes) == 2
    lo = np.min([m.bounds()[0] for m in meshes], axis=0)
    hi = np.max([m.bounds()[1] for m in meshes], axis=0)
    # Largest extent (x, 4 units) spans exactly [-1, 1]; the others keep proportions.
    assert lo[0] == -1.0 and hi[0] == 1.0
    assert np.allclose(lo, [-1, -0.25, -0.25]) and np.allclose(hi, [1, 0.25, 0.25])
    again = unitize_meshes(meshes)
    assert np.allclose(again[0].attributes["position"], meshes[0].attributes["position"])


@pytest.mark.parametrize("face,line,col,needle", [
    ("f 1 2 9", 5, 7, "vertex 9"),
    ("f 1 2 0", 5, 7, "index 0"),
    ("f 1 -7 3", 5, 5, "relative"),
    ("f 1 2/x 3", 5, 5, "2/x"),
    ("f 1/1 2 3", 5, 3, "texture coordinate 1"),
])
def test_obj_bad_face_index_is_located(tmp_path, face, line, col, needle):
    path = write(tmp_path / "bad.obj", f"# header\nv 0 0 0\nv 1 0 0\nv 0 1 0\n{face}\n")
    with pytest.raises(LoadError) as info:
        load_obj(path)
    text = str(info.value)
    assert f"bad.obj:{line}:{col}:" in text and needle in text


def test_obj_bad_number_is_located(tmp_path):
    path = write(tmp_path / "bad.obj", "v 0 0 0\nv 1 zero 0\n")
    with pytest.raises(LoadError, match=r"bad\.obj:2:5: error: bad number 'zero'"):
        load_obj(path)


def test_mtl_bad_number_is_located(tmp_path):
    write(tmp_path / "b.mtl", "newmtl a\nKd 1 0 0\nNs lots\n")
    path = write(tmp_path / "b.obj", "mtllib b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n")
    with pytest.raises(LoadError, match=r"b\.mtl:3:4:"):
        load_obj(path)


def test_missing_file_names_full_path(tmp_path):
    missing = tmp_path / "sub" / "nothere.obj"
    with pytest.raises(LoadError) as info:
        load_obj(str(missing))
    assert str(missing) in str(info.value)
    with pytest.raises(LoadError, match="MTL"):
        load_mtl(str(tmp_path / "x.mtl"))


def test_junk_and_unknown_directives_do_not_crash(tmp_path):
    junk = bytes(range(256)) * 4 + b"\nfoo bar\nvp 1 2\nl 1 2\n"
    (tmp_path / "junk.obj").write_bytes(junk + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 # tri\nf 1 2\n")
    warnings: list[str] = []
    (m,), _ = load_obj(str(tmp_path / "junk.obj"), warnings=warnings)
    assert len(m.indices) == 3
    assert any("fewer than 3" in w for w in warnings)
    assert any("line/point" in w for w in warnings)
    # A file of nothing but junk has nothing to draw: a located LoadError, not a crash.
    (tmp_path / "only.bin").write_bytes(bytes(range(256)) * 8)
    with pytest.raises(LoadError, match="no faces"):
        load_obj(str(tmp_path / "only.bin"))
    (tmp_path / "huge.obj").write_text("v 0 0 0\nf 1 1 99999999999999999999999\n")
    with pytest.raises(LoadError, match="huge.obj:2"):
        load_obj(str(tmp_path / "huge.obj"))


def test_windows_paths_and_crlf(tmp_path):
    (tmp_path / "mats").mkdir()
    write(tmp_path / "mats" / "w.mtl", "newmtl w\r\nKd 0 1 0\r\nmap_Kd ..\\tex\\a.png\r\n")
    path = write(tmp_path / "w.obj", "mtllib mats\\w.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl w\r\nf 1 2 3\r\n")
    (m,), mats = load_obj(path)
    assert m.material == "w" and mats["w"].diffuse == (0.0, 1.0, 0.0, 1.0)
    assert mats["w"].diffuse_texture == os.path.join(str(tmp_path), "tex/a.png")


def test_large_obj_loads_quickly(tmp_path):
    # A 100x100 quad grid = 20k triangles; timing scales linearly, so 100k stays in seconds.
    n = 100
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    verts = "".join(f"v {a} {b} 0\n" for a, b in zip(i.ravel(), j.ravel()))
    a = (i[:-1, :-1] * (n + 1) + j[:-1, :-1] + 1).ravel()
    faces = "".join(f"f {p} {p + n + 1} {p + n + 2} {p + 1}\n" for p in a)
    path = write(tmp_path / "big.obj", verts + faces)
    start = time.perf_counter()
    (m,), _ = load_obj(path)
    elapsed = time.perf_counter() - start
    assert len(m.indices) // 3 == 2 * n * n and m.vertex_count == (n + 1) ** 2
    assert np.allclose(m.attributes["normal"], [0, 0, 1])
    assert elapsed < 1.0
