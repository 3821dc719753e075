"""Nau3D's events beyond TimeSensor -> PositionInterpolator (issue 23, the Ogre tests' sensors and
routes): ProximitySensor fed by a camera's moves, ENTER_TIME/EXIT_TIME routed to ACTIVATE/DEACTIVATE,
TIMESENSOR_FRACTION_CHANGED -> ANIMATE, and what Nau3D ignores (a misspelled <cicleInterval>, a route
whose events are swapped) warned, located. Real renders, one second per frame."""
from __future__ import annotations

import numpy as np
import pytest

import nauscat

XML = """<?xml version="1.0" ?>
<project name="events" width=32 height=32>
  <assets>
    <scenes>
      <scene name="Mover">
        <geometry name="b" type="BOX" material="__Emission White"><SCALE x=0.25 y=0.25 z=0.25 /></geometry>
      </scene>
    </scenes>
    <viewports><viewport name="V"><CLEAR_COLOR r=0 g=0 b=0 a=1 /></viewport></viewports>
    <cameras><camera name="C"><viewport name="V" />
      <projection TYPE="ORTHO" LEFT=-2 RIGHT=2 BOTTOM=-2 TOP=2 NEAR=0.1 FAR=10 />
      <POSITION x=0 y=0 z=5 /><VIEW x=0 y=0 z=-1 /></camera></cameras>
    <sensors>
      <sensor name="clock" class="TimeSensor"><enabled value=ENABLED /><loop value=1 /><secondsToStart value=0 />
        <CYCLE value=4 /></sensor>
      <sensor name="near" class="ProximitySensor"><enabled value=1 /><center x=0 y=0 z=0 />
        <size x=9 y=9 z=9 /></sensor>
    </sensors>
    <interpolators><interpolator name="path" class="PositionInterpolator"><keyFrames>
      <keyFrame key=0 x=-1 /><keyFrame key=0.5 x=1 y=1 /><keyFrame key=1 x=1 y=-1 />
    </keyFrames></interpolator></interpolators>
    <routes>
      <route name="cam" sender="C" receiver="near" eventOut="CAMERA_POSITION" eventIn="PROXIMITY" />
      <route name="enter" sender="near" receiver="clock" eventOut="ENTER_TIME" eventIn="ACTIVATE" />
      <route name="exit" sender="near" receiver="clock" eventOut="EXIT_TIME" eventIn="DEACTIVATE" />
      <route name="r1" sender="clock" receiver="path" FRACTION />
      <route name="r2" sender="path" receiver="Mover" eventOut="INTERPOLATOR_POSITION" eventIn="SET_POSITION" />
    </routes>
  </assets>
  <pipelines><pipeline name="p"><pass class="default" name="draw"><scenes><scene name="Mover" /></scenes>
    <camera name="C" /></pass></pipeline></pipelines>
</project>
"""
ROUTE = 'eventOut="TIMESENSOR_FRACTION_CHANGED" eventIn="SET_INTERPOLATOR_FRACTION"'


def load(write_files, enabled="0", cycle="cycleInterval", route=ROUTE):
    text = XML.replace("ENABLED", enabled).replace("CYCLE", cycle).replace("FRACTION", route)
    root = write_files({"p.xml": text})
    return nauscat.load(str(root / "p.xml")), text


def centre(rt) -> tuple[float, float]:
    """The box's centre in scene units (ortho ±2 over 32 px)."""
    ys, xs = np.nonzero(rt.read()[::-1, :, 0] > 128)
    return (xs.mean() + 0.5) / 8 - 2, (ys.mean() + 0.5) / 8 - 2


def test_a_camera_entering_a_proximity_box_starts_the_clock_and_leaving_stops_it(write_files, runtime_factory):
    """The clock is disabled. Frame 0 (t = 0): the camera has not moved, nothing is sent. Before frame 1
    the camera moves to z = 4, inside the 9-unit box: ENTER_TIME -> ACTIVATE at t = 1, the cycle starts
    then (secondsToStart 0), so at t = 2 the fraction is 0.25: the box is at (0, 0.5). Before frame 3
    the camera moves back to z = 5 (outside): EXIT_TIME -> DEACTIVATE, the box stays where it was."""
    project, _ = load(write_files)
    rt = runtime_factory(project)
    rt.frame_time = 1.0
    seen = []
    for frame in range(5):
        if frame in (1, 3):
            rt.cameras["C"].values["POSITION"] = (0.0, 0.0, 4.0 if frame == 1 else 5.0, 1.0)
        rt.render(1)
        seen.append(centre(rt))
    expected = [(0, 0), (0, 0), (0, 0.5), (0, 0.5), (0, 0.5)]
    np.testing.assert_allclose(seen, expected, atol=1 / 16)
    assert not [d for d in rt.diagnostics if "route" in d.message or "sensor" in d.message.lower()]


def test_a_misspelled_cycle_interval_is_ignored_as_nau3d_ignores_it(write_files, runtime_factory):
    project, text = load(write_files, enabled="1", cycle="cicleInterval")
    (tag,) = [d for d in project.warnings if "<cicleInterval>" in d.message]
    assert "is ignored, as Nau3D ignores it (did you mean 'cycleInterval'?)" in tag.message
    assert tag.location.line_col[0] == text.splitlines().index(
        next(line for line in text.splitlines() if "<cicleInterval" in line)) + 1
    (zero,) = [d for d in project.warnings if "cycleInterval is 0 (not given: Nau3D's default)" in d.message]
    rt = runtime_factory(project)
    rt.frame_time = 1.0
    for _ in range(3):  # enabled, but a cycle of 0 sends no fraction: the box never moves
        rt.render(1)
        np.testing.assert_allclose(centre(rt), (0, 0), atol=1 / 16)


def test_a_route_with_its_events_swapped_never_fires_and_says_so(write_files, runtime_factory):
    """ogreskeletontest: eventIn="TIMESENSOR_FRACTION_CHANGED" eventOut="ANIMATE". Nau3D's route listens
    for eventOut from its sender, which never sends ANIMATE: the route never fires there either."""
    swapped = 'eventIn="TIMESENSOR_FRACTION_CHANGED" eventOut="SET_INTERPOLATOR_FRACTION"'
    project, _ = load(write_files, enabled="1", route=swapped)
    (d,) = [d for d in project.warnings if "route 'r1'" in d.message]
    assert "never sends SET_INTERPOLATOR_FRACTION (it sends TIMESENSOR_FRACTION_CHANGED)" in d.message
    assert "look swapped, so the route never fires, as in Nau3D" in d.message
    assert [r.name for r in project.animation.routes] == ["cam", "enter", "exit", "r2"]
    rt = runtime_factory(project)
    rt.frame_time = 1.0
    rt.render(2)
    np.testing.assert_allclose(centre(rt), (0, 0), atol=1 / 16)


ANIMATE = 'eventOut="TIMESENSOR_FRACTION_CHANGED" eventIn="ANIMATE"'
FACE = """<mesh><submeshes>
  <submesh material="__Emission White" usesharedvertices="false">
    <faces count="2"><face v1="0" v2="1" v3="2"/><face v1="0" v2="2" v3="3"/></faces>
    <geometry vertexcount="4"><vertexbuffer positions="true">
      <vertex><position x="0" y="0" z="0"/></vertex><vertex><position x="1" y="0" z="0"/></vertex>
      <vertex><position x="1" y="1" z="0"/></vertex><vertex><position x="0" y="1" z="0"/></vertex>
    </vertexbuffer></geometry>
  </submesh></submeshes>
  <poses><pose target="submesh" index="0" name="wide">
    <poseoffset index="1" x="1" y="0" z="0"/><poseoffset index="2" x="1" y="0" z="0"/></pose></poses>
  <animations><animation name="grow" length="8"><tracks><track target="submesh" index="0" type="pose">
    <keyframes><keyframe time="0"><poseref poseindex="0" influence="0"/></keyframe>
      <keyframe time="8"><poseref poseindex="0" influence="1"/></keyframe></keyframes>
  </track></tracks></animation></animations>
</mesh>"""


def test_animate_plays_an_ogre_pose_animation(write_files, runtime_factory):
    """A unit square whose pose 'wide' moves its right edge by +1; the animation (length 8) takes the
    pose's influence from 0 at time 0 to 1 at time 8. The clock (cycle 4, from t = 0) sends t / 4, which
    ANIMATE plays at (t / 4) x 8: at t = 1, 2, 3 the influence is 0.25, 0.5, 0.75, so the square's right
    edge is at x = 1.25, 1.5, 1.75: columns (x + 2) x 8 of the 32-pixel ortho view, 26, 28, 30."""
    text = XML.replace("ENABLED", "1").replace("CYCLE", "cycleInterval").replace(
        'receiver="path" FRACTION', f'receiver="Mover" {ANIMATE}').replace(
        '<geometry name="b" type="BOX" material="__Emission White"><SCALE x=0.25 y=0.25 z=0.25 /></geometry>',
        '<file name="face.mesh.xml"/>')
    root = write_files({"p.xml": text, "face.mesh.xml": FACE})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    rt.frame_time = 1.0
    edges = []
    for _ in range(4):
        rt.render(1)
        lit = np.nonzero((rt.read()[..., 0] > 128).any(axis=0))[0]
        edges.append((int(lit.min()), int(lit.max()) + 1))
    assert edges == [(16, 24), (16, 26), (16, 28), (16, 30)]  # t = 0 sends nothing: the bind pose
    assert not [d for d in rt.diagnostics if "ANIMATE" in d.message or "pose" in d.message]


def test_animate_on_a_scene_without_a_pose_animation_is_reported_once(write_files, runtime_factory):
    text = XML.replace("ENABLED", "1").replace("CYCLE", "cycleInterval").replace(
        'receiver="path" FRACTION', f'receiver="Mover" {ANIMATE}')
    root = write_files({"p.xml": text})
    rt = runtime_factory(nauscat.load(str(root / "p.xml")))
    rt.frame_time = 1.0
    rt.render(3)
    (d,) = [d for d in rt.diagnostics if "ANIMATE" in d.message]
    assert "route 'r1' sends ANIMATE to scene 'Mover', whose models have no Ogre pose animation" in d.message


@pytest.mark.parametrize("edit, message", [
    (('class="ProximitySensor"', 'class="VisibilitySensor"'), "class 'VisibilitySensor' is not supported"),
    (('eventOut="ENTER_TIME"', 'eventOut="TIMESENSOR_IS_ACTIVE"'), "ProximitySensor TIMESENSOR_IS_ACTIVE -> "
                                                                   "ACTIVATE is not supported"),
    (('receiver="near" eventOut="CAMERA_POSITION"', 'receiver="clock" eventOut="CAMERA_POSITION"'),
     "receiver 'clock' is no ProximitySensor"),
])
def test_events_nauscat_does_not_run_are_refused_located(write_files, edit, message):
    text = XML.replace("ENABLED", "0").replace("CYCLE", "cycleInterval").replace("FRACTION", ROUTE).replace(*edit)
    root = write_files({"p.xml": text})
    with pytest.raises(nauscat.LoadError) as info:
        nauscat.load(str(root / "p.xml"))
    d = next(d for d in info.value.diagnostics if message in d.message)
    assert d.severity == "error" and d.location.line_col[0] > 1


def test_pose_influences_follow_nau3d_getinfluences():
    from nauscat.geometry.ogreposes import influences

    track = [(0.0, {0: 0.0}), (4.0, {0: 1.0, 1: 0.5}), (8.0, {1: 1.0})]
    assert influences(track, 0.0) == {} and influences(track, -1.0) == {}  # at or before the first keyframe
    assert influences(track, 9.0) == {}  # after the last
    assert influences(track, 2.0) == {0: 0.5, 1: 0.25}  # pose 1 is absent (0) at the first keyframe
    assert influences(track, 6.0) == {0: 0.5, 1: 0.75}  # pose 0 is absent at the last


def test_pose_offsets_follow_the_meshs_vertex_order_and_bad_ones_are_located(tmp_path):
    from nauscat.errors import LoadError
    from nauscat.geometry import load_model

    # faces use vertex 3 first: the mesh's vertices are 3, 1, 2 (0 is unused); the offset on vertex 2 lands on
    # the mesh's third vertex
    face = FACE.replace('<face v1="0" v2="1" v3="2"/><face v1="0" v2="2" v3="3"/>', '<face v1="3" v2="1" v3="2"/>') \
        .replace('<faces count="2">', '<faces count="1">')
    path = tmp_path / "f.mesh.xml"
    path.write_text(face)
    (mesh,), _ = load_model(str(path), lambda p, what: open(p, "rb").read())
    np.testing.assert_allclose(mesh.poses.offsets[0], [[0, 0, 0], [1, 0, 0], [1, 0, 0]])
    np.testing.assert_allclose(mesh.poses.positions(0.5)[:, 0], [0, 1.5, 1.5])  # time 4 of 8: influence 0.5
    for bad, message in (('index="2" x="1"', "a pose offset names vertex 7, but the geometry has 4 vertices"),
                         ('target="submesh" index="0"', "pose 'wide' targets submesh 3, which the mesh does not draw")):
        broken = FACE.replace(bad, bad.replace('"2"', '"7"') if "target" not in bad else 'target="submesh" index="3"')
        path.write_text(broken)
        with pytest.raises(LoadError) as info:
            load_model(str(path), lambda p, what: open(p, "rb").read())
        d = info.value.diagnostics[0]
        assert message in d.message and d.location.line_col[0] > 1
