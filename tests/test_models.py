"""The model readers on real files: Nau3D's Teapot.3ds through Assimp (against the Utah teapot's known
proportions), Collada node transforms, PLY and STL, Assimp's errors located (its reason hidden for a
file outside the project), the bytes the access rule passed being what Assimp reads, .nbo read (test_nbo.py)
by name, Ogre XML meshes with Nau3D's material names, the OBJ reader on every OBJ of the corpus, and
Nau3D's terrain grid. CPU only (no GL); the renders of these models are in test_assets.py."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.files import read_regular
from nauscat.geometry import load_model, luminance, terrain_mesh, unitize_meshes

CORPUS = Path(os.environ.get("NAUSCAT_CORPUS", Path(__file__).resolve().parents[1].parent / "shared" /
                             "nau3d-projects"))
MODELS = CORPUS.parent / "models"
SHARED = CORPUS.parent
needs_corpus = pytest.mark.corpus  # skipped, with the reason, without ../shared (conftest)


def read(path, what="model"):
    return read_regular(str(path), f"{what} file")


# ------------------------------------------------------------------------------------ Assimp models
@needs_corpus
def test_teapot_3ds_through_assimp():
    """Nau3D's Teapot.3ds (3ds max's Utah teapot, 50 units in radius), as the lighting projects load it
    (param UNITIZE SWAP_YZ). The Utah teapot's proportions are known: the body is 2r = 100 across, the
    body height 3.15/4 of that (78.75), spout tip to handle 6.434/4 of it (160.85). SWAP_YZ, applied
    to the mesh before the node transforms as Nau3D applies it, stands it upright: its height is y."""
    meshes, materials = load_model(str(MODELS / "Teapot.3ds"), read, swap_yz=True)
    assert len(meshes) == 1 and list(materials) == ["Default"]  # 3ds' unnamed material, Nau3D's "Default"
    mesh = meshes[0]
    assert mesh.vertex_count == 20706 and len(mesh.indices) == 3 * 40000  # 40000 triangles
    lo, hi = mesh.bounds()
    np.testing.assert_allclose(hi - lo, (160.85, 78.75, 100.0), atol=0.01)
    assert abs(lo[1] - 0.129) < 0.01  # it stands on y = 0 (3ds max's pivot, 0.13 below the base)
    n = mesh.attributes["normal"]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-4)  # generated smooth normals
    # the lid's knob is the highest point; its normal there points up
    top = np.argmax(mesh.attributes["position"][:, 1])
    assert n[top, 1] > 0.9
    (unit,) = unitize_meshes(meshes)
    lo, hi = unit.bounds()
    np.testing.assert_allclose(hi - lo, np.array((160.85, 78.75, 100.0)) * 2 / 160.85, atol=1e-3)
    np.testing.assert_allclose((lo + hi) / 2, 0.0, atol=1e-5)
    assert materials["Default"].diffuse == pytest.approx((0.698, 0.698, 0.698, 1.0), abs=1e-3)
    assert materials["Default"].shininess == 50.0


COLLADA = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><up_axis>Y_UP</up_axis></asset>
  <library_effects><effect id="fx"><profile_COMMON><technique sid="t"><lambert>
    <diffuse><color>1 0 0 1</color></diffuse></lambert></technique></profile_COMMON></effect></library_effects>
  <library_materials><material id="red" name="red"><instance_effect url="#fx"/></material></library_materials>
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 0 1 0 1 1 0</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
        <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <polylist count="1" material="m"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4</vcount>
      <p>0 1 3 2</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="a" name="a"><matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
      <instance_geometry url="#tri"><bind_material><technique_common><instance_material symbol="m" target="#red"/>
      </technique_common></bind_material></instance_geometry></node>
    <node id="b" name="b"><matrix>2 0 0 0 0 2 0 0 0 0 2 -3 0 0 0 1</matrix>
      <instance_geometry url="#tri"><bind_material><technique_common><instance_material symbol="m" target="#red"/>
      </technique_common></bind_material></instance_geometry></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""
PLY = """ply
format ascii 1.0
element vertex 5
property float x
property float y
property float z
element face 2
property list uchar int vertex_indices
end_header
0 0 0
2 0 0
2 2 0
0 2 0
1 1 1
4 0 1 2 3
3 0 1 4
"""
STL = """solid s
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 3 0 0
  vertex 0 3 0
 endloop
endfacet
endsolid s
"""


def test_collada_nodes_place_one_mesh_twice_with_its_material(tmp_path):
    """A Collada quad (one polygon, triangulated) placed by two nodes (a translation by 5 in x, and a
    scale by 2 with a translation by -3 in z): drawn twice, each with its node's transform; the material
    keeps its Collada name and diffuse colour."""
    path = tmp_path / "quad.dae"
    path.write_text(COLLADA)
    meshes, materials = load_model(str(path), read)
    assert [m.material for m in meshes] == ["red", "red"]
    assert materials["red"].diffuse == (1.0, 0.0, 0.0, 1.0)
    (lo_a, hi_a), (lo_b, hi_b) = (m.bounds() for m in meshes)
    np.testing.assert_allclose([lo_a, hi_a], [[5, 0, 0], [6, 1, 0]], atol=1e-6)
    np.testing.assert_allclose([lo_b, hi_b], [[0, 0, -3], [2, 2, -3]], atol=1e-6)
    assert all(m.vertex_count == 4 and len(m.indices) == 6 for m in meshes)
    # the quad lies in z = const, counter-clockwise seen from +z: its normals are +z
    np.testing.assert_allclose(meshes[1].attributes["normal"], np.tile([0, 0, 1], (4, 1)), atol=1e-6)


def test_ply_and_stl_through_assimp(tmp_path):
    """PLY: a square (triangulated to 2) and a triangle standing out of it, 5 vertices once joined;
    its normals are generated (the file has none). STL: one triangle, its material Assimp's default."""
    (tmp_path / "a.ply").write_text(PLY)
    (tmp_path / "a.stl").write_text(STL)
    (ply,), _ = load_model(str(tmp_path / "a.ply"), read)
    assert len(ply.indices) == 9 and ply.vertex_count <= 7
    n = ply.attributes["normal"]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-5)
    lo, hi = ply.bounds()
    np.testing.assert_allclose([lo, hi], [[0, 0, 0], [2, 2, 1]])
    (stl,), materials = load_model(str(tmp_path / "a.stl"), read)
    assert stl.vertex_count == 3 and len(stl.indices) == 3
    np.testing.assert_allclose(stl.bounds()[1], (3, 3, 0))
    assert list(materials) == [stl.material]


def test_a_model_assimp_cannot_read_is_a_located_error_with_its_reason(tmp_path):
    bad = tmp_path / "junk.3ds"
    bad.write_bytes(b"\x4d\x4d" + b"\xff" * 64)
    with pytest.raises(LoadError) as info:
        load_model(str(bad), read)
    d = info.value.diagnostics[0]
    assert d.location.path == str(bad)
    assert f"cannot read model {bad}: Assimp: " in d.message and len(d.message) > len(f"cannot read model {bad}: Assimp: ")
    assert "nauscat-model-" not in d.message  # Assimp's reason names the model, not the private copy it read
    with pytest.raises(LoadError) as info:  # outside the project: where, and that there is a reason, not what
        load_model(str(bad), read, quotable=False)
    assert "its reason is not shown" in info.value.diagnostics[0].message


def test_assimp_reads_the_bytes_the_access_rule_passed(tmp_path):
    """Assimp is handed a private copy of the bytes the project's reader returned, never the path:
    what the reader gives is what is drawn, even if the file on disk says something else."""
    (tmp_path / "a.stl").write_text(STL)
    other = STL.replace("vertex 3 0 0", "vertex 7 0 0")
    (stl,), _ = load_model(str(tmp_path / "a.stl"), lambda p, what: other.encode())
    np.testing.assert_allclose(stl.bounds()[1], (7, 3, 0))


def test_an_nbo_that_is_not_one_is_a_located_error_when_drawn(write_files, runtime_factory):
    """.nbo is read (nbo.py, test_nbo.py); three bytes are not an .nbo: located, no traceback."""
    root = write_files({"p.xml": """<?xml version="1.0"?>
<project name="N"><assets><scenes><scene name="S">
  <file name="sponza.nbo"/>
 </scene></scenes><cameras><camera name="C"/></cameras></assets>
 <pipelines><pipeline name="p"><pass class="default" name="d"><scenes><scene name="S"/></scenes><camera name="C"/></pass>
 </pipeline></pipelines>
</project>""", "sponza.nbo": "NBO"})
    with pytest.raises(LoadError) as info:
        runtime_factory(nauscat.load(str(root / "p.xml"))).render()
    (d,) = info.value.diagnostics
    assert d.location.path == str(root / "sponza.nbo")
    assert "the file ends inside the count of materials: 4 byte(s) needed, 3 left (at byte 0 of 3)" in d.message


# ------------------------------------------------------------------------------------ Ogre XML
OGRE = """<mesh>
  <sharedgeometry vertexcount="4">
    <vertexbuffer positions="true" texture_coords="2">
      <vertex><position x="0" y="0" z="0"/><texcoord u="0" v="0"/><texcoord u="0.5" v="0.25"/></vertex>
      <vertex><position x="1" y="0" z="0"/><texcoord u="1" v="0"/><texcoord u="0.5" v="0.25"/></vertex>
      <vertex><position x="0" y="1" z="0"/><texcoord u="0" v="1"/><texcoord u="0.5" v="0.25"/></vertex>
      <vertex><position x="1" y="1" z="0"/><texcoord u="1" v="1"/><texcoord u="0.5" v="0.25"/></vertex>
    </vertexbuffer>
  </sharedgeometry>
  <submeshes>
    <submesh material="green_OgreMax" usesharedvertices="true" operationtype="triangle_strip">
      <faces count="2"><face v1="0" v2="1" v3="2"/><face v1="3"/></faces>
    </submesh>
    <submesh usesharedvertices="false" use32bitindexes="false" operationtype="triangle_list">
      <faces count="1"><face v1="0" v2="1" v3="2"/></faces>
      <geometry vertexcount="3">
        <vertexbuffer positions="true" normals="true">
          <vertex><position x="0" y="0" z="5"/><normal x="0" y="0" z="2"/></vertex>
          <vertex><position x="0" y="2" z="5"/><normal x="0" y="0" z="2"/></vertex>
          <vertex><position x="2" y="0" z="5"/><normal x="0" y="0" z="2"/></vertex>
        </vertexbuffer>
      </geometry>
    </submesh>
  </submeshes>
  <submeshnames><submeshname name="square" index="0"/></submeshnames>
  <skeletonlink name="fish.skeleton"/>
</mesh>
"""


def test_ogre_xml_mesh_with_nau_material_names(tmp_path):
    """Submeshes named by their material= (Nau3D's names; 'Default Ogre Material' when absent), shared
    and own geometry, a triangle strip made a list with every second triangle re-wound, normals
    generated where the vertices have none (and normalised where they have), the skeleton reported."""
    path = tmp_path / "box.mesh.xml"
    path.write_text(OGRE)
    warnings: list[str] = []
    (square, tri), materials = load_model(str(path), read, warnings=warnings)
    assert (square.name, square.material) == ("square", "green_OgreMax")
    assert tri.material == "Default Ogre Material" and set(materials) == {"green_OgreMax", "Default Ogre Material"}
    assert square.vertex_count == 4 and square.indices.tolist() == [0, 1, 2, 2, 1, 3]
    # both strip triangles are counter-clockwise seen from +z, so the generated normals are +z
    np.testing.assert_allclose(square.attributes["normal"], np.tile([0, 0, 1], (4, 1)), atol=1e-6)
    np.testing.assert_allclose(square.attributes["texCoord0"][3], (1, 1))
    np.testing.assert_allclose(square.attributes["texCoord1"], np.tile([0.5, 0.25], (4, 1)))  # a second set
    np.testing.assert_allclose(tri.attributes["normal"], np.tile([0, 0, 1], (3, 1)))
    np.testing.assert_allclose(tri.bounds()[1], (2, 2, 5))
    assert any("<skeletonlink>" in w and "bind pose" in w for w in warnings)


def test_ogre_xml_errors_are_located(tmp_path):
    path = tmp_path / "bad.mesh.xml"
    path.write_text(OGRE.replace('<face v1="3"/>', '<face v1="9"/>'))
    with pytest.raises(LoadError) as info:
        load_model(str(path), read)
    d = info.value.diagnostics[0]
    assert "refers to vertex 9, but the geometry has 4 vertices" in d.message and d.location.line_col[0] == 12
    path.write_text(OGRE.replace('x="1" y="0"', 'x="one" y="0"', 1))
    with pytest.raises(LoadError) as info:
        load_model(str(path), read)
    assert "x='one' is not a number" in str(info.value) and info.value.diagnostics[0].location.line_col[0] == 5
    path.write_text("<mesh><submeshes>")
    with pytest.raises(LoadError) as info:
        load_model(str(path), read)
    assert "not a well-formed Ogre XML mesh" in str(info.value)
    # outside the project's folder a message says where, never what the file holds
    with pytest.raises(LoadError) as info:
        load_model(str(path), read, quotable=False)
    d = info.value.diagnostics[0]
    assert "submeshes" not in d.message and "is not shown" in d.message and d.location.line_col == (1, 18)


# ------------------------------------------------------------------------------------ OBJ
def test_obj_face_with_a_trailing_slash(tmp_path):
    """Maya's exporter writes 'f 1/1/1/' (Nau3D's plane.obj): the trailing slash ends the vertex."""
    (tmp_path / "p.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                                    "f 1/1/1/ 2/2/1/ 3/3/1\n")
    (mesh,), _ = load_model(str(tmp_path / "p.obj"), read)
    assert mesh.vertex_count == 3
    np.testing.assert_allclose(mesh.attributes["texCoord0"], [[0, 0], [1, 0], [0, 1]])
    (tmp_path / "q.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1// 2 3\n")
    with pytest.raises(LoadError) as info:
        load_model(str(tmp_path / "q.obj"), read)
    assert "bad face vertex '1/1/1//'" in str(info.value)


@needs_corpus
def test_every_obj_under_shared_parses():
    """Every OBJ Nau3D's projects and models folder hold reads without an error, every face is kept,
    and every material a face uses is defined by its MTL (no default stand-ins)."""
    objs = sorted(SHARED.rglob("*.obj"))
    assert len(objs) >= 12
    for path in objs:
        warnings: list[str] = []
        meshes, materials = load_model(str(path), read, warnings=warnings)
        faces = sum(1 for line in path.read_text(errors="replace").splitlines() if line.startswith("f "))
        assert meshes and sum(len(m.indices) for m in meshes) >= 3 * faces, path
        assert not [w for w in warnings if "not defined" in w or "face" in w], (path, warnings)
        assert {m.material for m in meshes} <= set(materials)


# ------------------------------------------------------------------------------------ terrain
def test_terrain_mesh_follows_nau3d():
    """A 3 x 2 height map (row 0 = the image's bottom row): one vertex per pixel at (w - W/2, L, h - H/2),
    texture coordinates (h / W, w / H), normals (-2 dL/dw, 4, -2 dL/dh) normalised with central
    differences (0 at the border), two counter-clockwise triangles per cell."""
    L = np.array([[0.0, 0.5, 1.0], [0.25, 0.25, 0.25]], np.float32)
    mesh = terrain_mesh(L, "ground")
    p = mesh.attributes["position"]
    np.testing.assert_allclose(p[:, 0], [-1.5, -0.5, 0.5] * 2)
    np.testing.assert_allclose(p[:, 2], [-1, -1, -1, 0, 0, 0])
    np.testing.assert_allclose(p[:, 1], L.reshape(-1))
    np.testing.assert_allclose(mesh.attributes["texCoord0"][4], (1 / 3, 1 / 2))
    n = mesh.attributes["normal"]
    np.testing.assert_allclose(n[1], np.array([-2.0, 4.0, 0.0]) / np.sqrt(20.0), atol=1e-6)  # dL/dw = 1 at (0, 1)
    np.testing.assert_allclose(n[0], (0, 1, 0), atol=1e-6)  # border column: no difference
    assert mesh.indices.tolist() == [0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2]
    tri = p[mesh.indices.reshape(-1, 3), :3]
    up = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])[:, 1]
    assert (up > 0).all()  # counter-clockwise seen from above
    np.testing.assert_allclose(luminance(np.full((1, 1, 3), (255, 0, 0), np.uint8)), [[0.212671]], atol=1e-6)
