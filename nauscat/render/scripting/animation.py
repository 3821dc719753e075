"""Nau3D's events, run at the start of every frame (its FRAME_BEGIN): a camera a route listens to sends
CAMERA_POSITION when it has moved, to ProximitySensors (PROXIMITY), which send ENTER_TIME / EXIT_TIME
when it enters or leaves their box, routed to sensors as ACTIVATE / DEACTIVATE; each enabled TimeSensor
sends the fraction of its cycle, routes forward it to PositionInterpolators, whose interpolated vec4 is
routed on to a scene as SET_POSITION (the scene's transform becomes a translation by xyz) or
SET_ROTATION (a rotation of w degrees about xyz) — the whole scene transform is replaced, the
objects' own transforms stay, as in Nau3D's scenes (nau3d-format.md §4.7).

Time is the runtime's clock (`Runtime.elapsed_seconds`: the wall clock, or frame × `frame_time`
when a run is to be repeatable). A TimeSensor fires while the time is past secondsToStart; a looping
one starts its cycle again after cycleInterval, one that does not loop stops there and its
receivers keep the last values they got. A fraction routed to a scene as ANIMATE plays its Ogre
meshes' first pose animation at that fraction of its length (geometry/ogreposes.py); skeletal
animation is not run.

Nau3D's camera sends CAMERA_POSITION only when user input moves it, and without its position in the
event (nau/src/nau/scene/camera.cpp: the event's data is never set); nauscat sends the position."""
from __future__ import annotations

import numpy as np

from ...project import model as m
from ...geometry.transforms import model_matrix, normal_matrix, rotate, translate


class Animator:
    def __init__(self, runtime, animation: m.Animation):
        self.rt = runtime
        self.animation = animation
        self.sensors = {s.name: _SensorState(s) for s in animation.sensors if isinstance(s, m.TimeSensor)}
        self.proximity = {s.name: _Proximity(s) for s in animation.sensors if isinstance(s, m.ProximitySensor)}
        # cameras a route listens to: each sends CAMERA_POSITION when it has moved since the last frame
        self.cameras = {r.sender: tuple(runtime.cameras[r.sender].values["POSITION"][:3])
                        for r in animation.routes if r.event_out == "CAMERA_POSITION"}
        self.t = 0.0
        self.interpolators = {i.name: i for i in animation.interpolators}
        self.routes: dict[tuple[str, str], list[m.Route]] = {}
        for r in animation.routes:
            self.routes.setdefault((r.sender, r.event_out), []).append(r)
        # every animated scene's items get their own model matrix (the draw items share it), and
        # each keeps its object transform: the scene's part is what the events replace
        self.scenes: dict[str, list[tuple]] = {}
        for r in animation.routes:
            if r.event_in in ("SET_POSITION", "SET_ROTATION") and r.receiver not in self.scenes:
                scene = runtime.project.scenes[r.receiver]
                base = np.linalg.pinv(model_matrix(scene.values))
                entries = []
                for item in runtime.resources.scene(r.receiver):
                    item.model = np.array(item.model, dtype=float)  # its own array, updated in place
                    entries.append((item, base @ item.model))
                self.scenes[r.receiver] = entries
        self.animated = {id(item.model) for entries in self.scenes.values() for item, _ in entries}
        self.transforms: dict[str, np.ndarray] = {}  # the last transform each scene received

    def step(self, t: float) -> None:
        changed: set[str] = set()
        self.t = t
        for name, last in self.cameras.items():
            position = tuple(self.rt.cameras[name].values["POSITION"][:3])
            if position != last:  # Nau3D's camera sends it when it moves
                self.cameras[name] = position
                self._send(name, "CAMERA_POSITION", position, changed)
        for name, state in self.sensors.items():
            fraction = state.fraction(t)
            if fraction is not None:
                self._send(name, "TIMESENSOR_FRACTION_CHANGED", fraction, changed)
        moved: dict[int, np.ndarray] = {}  # model array id -> old-to-new (for the draw items' centres)
        for scene in changed:
            matrix = self.transforms[scene]
            for item, own in self.scenes[scene]:
                new = matrix @ own
                moved[id(item.model)] = new @ np.linalg.pinv(item.model)
                item.model[...] = new
        if moved:
            self._refresh_draw_items(moved)

    def _send(self, sender: str, event: str, value, changed: set) -> None:
        for route in self.routes.get((sender, event), ()):
            if route.event_in == "SET_INTERPOLATOR_FRACTION":
                out = _interpolate(self.interpolators[route.receiver], float(value))
                if out is not None:
                    self._send(route.receiver, "INTERPOLATOR_POSITION", out, changed)
            elif route.event_in == "SET_POSITION":
                self.transforms[route.receiver] = translate(*value[:3])
                changed.add(route.receiver)
            elif route.event_in == "SET_ROTATION":
                self.transforms[route.receiver] = rotate(value[:3], value[3])
                changed.add(route.receiver)
            elif route.event_in == "PROXIMITY":
                for event in self.proximity[route.receiver].near(value):
                    self._send(route.receiver, event, self.t, changed)
            elif route.event_in in ("ACTIVATE", "DEACTIVATE"):
                target = self.sensors.get(route.receiver) or self.proximity.get(route.receiver)
                target.switch(route.event_in == "ACTIVATE", self.t)
            elif route.event_in == "ANIMATE":
                self._animate(route, float(value))

    def _animate(self, route: m.Route, fraction: float) -> None:
        """ANIMATE: each of the scene's meshes with an Ogre pose animation takes the positions of its
        first animation at fraction x length (geometry/ogreposes.py); its vertex buffer, if made, is
        rewritten. A scene with no pose animation is reported once and stays as it is."""
        res = self.rt.resources
        posed = [it.mesh for it in res.scene(route.receiver) if getattr(it.mesh, "poses", None) is not None]
        if not posed:
            self.rt.warn_once(f"route '{route.name}' sends ANIMATE to scene '{route.receiver}', whose models have "
                              "no Ogre pose animation (nauscat does not run skeletal animation): it stays in its "
                              "bind pose", route.loc)
        for mesh in posed:
            mesh.attributes["position"][:, :3] = mesh.poses.positions(fraction)
            buffers = res.vbos.get(id(mesh), (None, None))[0]
            if buffers is not None:
                buffers["position"].write(np.ascontiguousarray(mesh.attributes["position"], dtype="f4").tobytes())

    def _refresh_draw_items(self, moved: dict[int, np.ndarray]) -> None:
        """Draw items keep a normal matrix and a centre (ORDER_TYPE sorting): follow the new model."""
        for pr in self.rt.sequence:
            for run in pr.runs:
                for items in run.items.values():
                    for item in items:
                        change = moved.get(id(item.model))
                        if change is not None:
                            item.model_normal = normal_matrix(item.model)
                            item.centre = (change @ np.append(item.centre, 1.0))[:3]


class _SensorState:
    """A TimeSensor as Nau3D runs it: start = secondsToStart, stop = start + cycleInterval; past stop
    a looping sensor starts again (at that time), one that does not loop is disabled."""

    def __init__(self, sensor: m.TimeSensor):
        self.sensor = sensor
        self.enabled = sensor.enabled
        self.start = sensor.seconds_to_start
        self.stop = self.start + sensor.cycle_interval

    def switch(self, on: bool, t: float) -> None:
        """ACTIVATE (the cycle starts secondsToStart from now) or DEACTIVATE."""
        self.enabled = on
        if on:
            self.start = t + self.sensor.seconds_to_start
            self.stop = self.start + self.sensor.cycle_interval

    def fraction(self, t: float) -> float | None:
        if not self.enabled:
            return None
        cycle = self.sensor.cycle_interval
        if not cycle > 0:  # Nau3D divides by it; nauscat sends nothing (the loader warned)
            return None
        if t > self.stop:
            if not self.sensor.loop:
                self.enabled = False
                return None
            # Nau3D restarts at the frame's time; with a steady clock that is a whole number of cycles on
            self.start += cycle * np.floor((t - self.start) / cycle)
            self.stop = self.start + cycle
        if t > self.start:
            return (t - self.start) / cycle
        return None


class _Proximity:
    """A ProximitySensor as Nau3D runs it: sent a position (PROXIMITY) while enabled, it says
    ENTER_TIME when the position comes inside its box (|p - center| <= size / 2 on every axis) and
    EXIT_TIME when it leaves."""

    def __init__(self, sensor: m.ProximitySensor):
        self.enabled = sensor.enabled
        self.centre = np.asarray(sensor.center, float)
        self.half = np.asarray(sensor.size, float) * 0.5
        self.inside = False

    def switch(self, on: bool, t: float) -> None:
        self.enabled = on

    def near(self, position) -> list[str]:
        if not self.enabled:
            return []
        inside = bool(np.all(np.abs(self.centre - np.asarray(position[:3], float)) <= self.half))
        event = [] if inside == self.inside else ["ENTER_TIME" if inside else "EXIT_TIME"]
        self.inside = inside
        return event


def _interpolate(interpolator: m.Interpolator, fraction: float):
    """Linear between the two keys around `fraction`; None outside the keys (nothing is sent)."""
    keys = interpolator.keys
    for (k0, v0), (k1, v1) in zip(keys, keys[1:]):
        if k0 <= fraction <= k1:
            a = (fraction - k0) / (k1 - k0) if k1 > k0 else 0.0
            return tuple(x0 + a * (x1 - x0) for x0, x1 in zip(v0, v1))
    return None
