"""Ogre pose animation, read and evaluated as Nau3D does it (nau/src/nau/loader/ogreMeshLoader.cpp
loadPoses/loadPoseAnimations, nau/src/nau/geometry/meshPoseAnim.cpp, nau/src/nau/scene/scenePoses.cpp):

    <poses> <pose target="submesh"|"mesh" index=I name=N> <poseoffset index=V x= y= z=/>* </pose>* </poses>
    <animations> <animation name= length=> <tracks> <track index=I type="pose"> <keyframes>
        <keyframe time=T> <poseref poseindex=P influence=W/>* </keyframe>* </keyframes> </track>* </tracks>
    </animation>* </animations>

A pose belongs to submesh I (target "mesh": submesh 0), its index P counting that submesh's poses in
document order; a track drives submesh I. A scene sent ANIMATE with a fraction f plays its first
animation at time f * length: between two keyframes each pose's influence is interpolated linearly (a
pose missing from one keyframe has influence 0 there); at or before the first keyframe, and after the
last, no pose has influence (Nau3D's getInfluences returns an empty map there). A vertex's position is
its bind position plus the sum of influence x offset over the poses. Only positions move, as in Nau3D."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class PoseAnimation:
    name: str
    length: float
    tracks: dict[int, list[tuple[float, dict[int, float]]]] = field(default_factory=dict)  # submesh -> keyframes


@dataclass
class MeshPoses:
    """What a submesh's pose animation needs: its bind positions, its poses' offsets (one (N, 3) array
    each, in the mesh's vertex order), its index (a track's target) and the file's animations."""

    submesh: int
    bind: np.ndarray
    offsets: list[np.ndarray]
    animations: list[PoseAnimation]

    def positions(self, fraction: float) -> np.ndarray:
        """(N, 3) positions at `fraction` of the first animation."""
        out = self.bind.astype(np.float64).copy()
        if not self.animations:
            return out.astype(np.float32)
        anim = self.animations[0]
        for pose, weight in influences(anim.tracks.get(self.submesh, []), fraction * anim.length).items():
            if 0 <= pose < len(self.offsets):
                out += weight * self.offsets[pose]
        return out.astype(np.float32)


def influences(keyframes: list[tuple[float, dict[int, float]]], time: float) -> dict[int, float]:
    """Each pose's influence at `time` on a track (keyframes sorted by time), as MeshPoseAnim::getInfluences."""
    nxt = 0
    while nxt < len(keyframes) and keyframes[nxt][0] < time:
        nxt += 1
    if nxt == 0 or nxt == len(keyframes):  # at or before the first keyframe, after the last: none
        return {}
    (t0, before), (t1, after) = keyframes[nxt - 1], keyframes[nxt]
    a = (time - t0) / (t1 - t0) if t1 > t0 else 0.0
    return {p: before.get(p, 0.0) + a * (after.get(p, 0.0) - before.get(p, 0.0)) for p in {*before, *after}}


def read_poses(reader, root, geometry: dict[int, tuple[int, np.ndarray]]) -> dict[int, list[np.ndarray]]:
    """Submesh index -> its poses' offsets, each an (N, 3) array in the mesh's vertex order. `geometry`
    gives each drawn submesh's (vertex count of its geometry, the mesh's vertex order into it)."""
    out: dict[int, list[np.ndarray]] = {}
    poses = root.find("poses")
    for pose in (poses.iterfind("pose") if poses is not None else ()):
        target = pose.get("target") or ""
        index = reader.number(pose, "index", int) if target == "submesh" else 0
        if index not in geometry:
            reader.fail(f"pose '{pose.get('name') or ''}' targets submesh {index}, which the mesh does not draw; "
                        f"submeshes: {', '.join(map(str, sorted(geometry))) or 'none'}", pose)
        count, order = geometry[index]
        offsets = np.zeros((count, 3))
        for off in pose.iterfind("poseoffset"):
            v = reader.number(off, "index", int)
            if not 0 <= v < count:
                reader.fail(f"a pose offset names vertex {v}, but the geometry has {count} vertices", off)
            offsets[v] = [reader.number(off, a) for a in "xyz"]
        out.setdefault(index, []).append(offsets[order])
    return out


def read_animations(reader, root) -> list[PoseAnimation]:
    anims = root.find("animations")
    out = []
    for anim in (anims.iterfind("animation") if anims is not None else ()):
        pa = PoseAnimation(anim.get("name") or "", reader.number(anim, "length"))
        for track in anim.iterfind("tracks/track"):
            frames: dict[float, dict[int, float]] = {}
            for kf in track.iterfind("keyframes/keyframe"):
                refs = frames.setdefault(reader.number(kf, "time"), {})
                for ref in kf.iterfind("poseref"):
                    refs[int(reader.number(ref, "poseindex"))] = reader.number(ref, "influence")
            pa.tracks[reader.number(track, "index", int)] = sorted(frames.items())
        out.append(pa)
    return out
