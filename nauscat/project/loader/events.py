"""`<sensors>`, `<interpolators>`, `<routes>` (nau3d-format.md §4.7), as Nau3D's ProjectLoader reads
them (nau/src/nau/loader/projectLoader.cpp, nau/src/nau/event/*.cpp):

- a sensor's fields are looked up by name (TimeSensor: enabled, loop, secondsToStart, cycleInterval;
  ProximitySensor: enabled, center, size); Nau3D ignores any other child tag, so nauscat warns, located,
  and the field keeps Nau3D's default (Ogre's `<cicleInterval>` leaves cycleInterval at 0);
- a route listens for its `eventOut` from `sender` and sends it on to `receiver` as `eventIn` (Route::init
  is given them in that order); a route whose eventOut its sender never sends never fires in Nau3D: when
  its sender does send the route's eventIn (the two are swapped, as in the Ogre skeleton tests), nauscat
  warns and drops it, else it is an error.

The routes nauscat runs are ROUTES; render/scripting/animation.py runs them every frame."""
from __future__ import annotations

from .. import model as m
from ..xmlread import Node
from .context import Context, suggest, valid

FIELDS = {"TimeSensor": {"enabled": "bool", "loop": "bool", "secondsToStart": "float", "cycleInterval": "float"},
          "ProximitySensor": {"enabled": "bool", "center": "vec3", "size": "vec3"}}
# (sender kind, eventOut) -> {eventIn: receiver kind}
ROUTES = {("TimeSensor", "TIMESENSOR_FRACTION_CHANGED"): {"SET_INTERPOLATOR_FRACTION": "interpolator",
                                                          "ANIMATE": "scene"},
          ("interpolator", "INTERPOLATOR_POSITION"): {"SET_POSITION": "scene", "SET_ROTATION": "scene"},
          ("camera", "CAMERA_POSITION"): {"PROXIMITY": "ProximitySensor"},
          ("ProximitySensor", "ENTER_TIME"): {"ACTIVATE": "sensor", "DEACTIVATE": "sensor"},
          ("ProximitySensor", "EXIT_TIME"): {"ACTIVATE": "sensor", "DEACTIVATE": "sensor"}}


def load_animation(ctx: Context, sections: dict, scenes: dict, cameras: dict) -> None:
    sensors: dict[str, object] = {}
    for section in sections["events"]:
        ctx.err("<events> is not supported (nauscat runs <sensors>, <interpolators> and <routes>)", section.loc,
                demotable=True)
    for section in sections["sensors"]:
        for c in ctx.items(section, "sensor"):
            sensor = _sensor(ctx, c)
            if sensor is not None:
                ctx.define(sensors, sensor.name, sensor, c, "sensor")
    interpolators = {}
    for section in sections["interpolators"]:
        for c in ctx.items(section, "interpolator"):
            interpolator = _interpolator(ctx, c)
            if interpolator is not None:
                ctx.define(interpolators, interpolator.name, interpolator, c, "interpolator")
    kinds = {"TimeSensor": {n: s for n, s in sensors.items() if isinstance(s, m.TimeSensor)},
             "ProximitySensor": {n: s for n, s in sensors.items() if isinstance(s, m.ProximitySensor)},
             "sensor": sensors, "interpolator": interpolators, "scene": scenes, "camera": cameras}
    routes = []
    for section in sections["routes"]:
        for c in ctx.items(section, "route"):
            ctx.check_attrs(c, required=("name", "sender", "receiver", "eventOut", "eventIn"))
            route = m.Route(c.get("name", ""), c.get("sender", ""), c.get("receiver", ""), c.get("eventOut", ""),
                            c.get("eventIn", ""), c.loc)
            if _check_route(ctx, c, route, kinds):
                routes.append(route)
    if sensors or interpolators or routes:
        animation = m.Animation(tuple(sensors.values()), tuple(interpolators.values()), tuple(routes))
        ctx.fixups.append(lambda project: setattr(project, "animation", animation))


def _sensor(ctx: Context, c: Node):
    ctx.check_attrs(c, required=("name", "class"), allowed=("object",))
    name, cls = c.get("name", ""), c.get("class", "")
    fields = FIELDS.get(cls)
    if fields is None:
        ctx.err(f"sensor '{name}': class '{cls}' is not supported{suggest(cls, FIELDS)}; {valid(FIELDS)}",
                c.attr_loc("class"), demotable=True)
        return None
    got = {}
    for f in c.children:
        if f.tag not in fields:
            ctx.warn(f"<{f.tag}> in {cls} '{name}' is ignored, as Nau3D ignores it{suggest(f.tag, fields)}; "
                     f"{valid(fields)}", f.loc)
            continue
        if fields[f.tag] == "vec3":
            ctx.check_attrs(f, required=("x", "y", "z"))
            got[f.tag] = tuple(float(ctx.number(f, a, "float", 0.0) or 0.0) for a in "xyz")
        else:
            ctx.check_attrs(f, required=("value",))
            got[f.tag] = ctx.number(f, "value", "int" if fields[f.tag] == "bool" else "float", 0)
    if cls == "ProximitySensor":
        return m.ProximitySensor(name, bool(got.get("enabled", 0)), got.get("center", (0.0, 0.0, 0.0)),
                                 got.get("size", (0.0, 0.0, 0.0)), c.loc)
    sensor = m.TimeSensor(name, bool(got.get("enabled", 0)), bool(got.get("loop", 0)),
                          float(got.get("secondsToStart", 0.0) or 0.0), float(got.get("cycleInterval", 0.0) or 0.0),
                          c.loc)
    if not sensor.cycle_interval > 0:
        given = "cycleInterval" in got
        ctx.warn(f"TimeSensor '{name}': cycleInterval is {sensor.cycle_interval:g}"
                 + ("" if given else " (not given: Nau3D's default)") + ": the fraction is the time since the start "
                 "divided by it, so the sensor sends none", c.loc)
    return sensor


def _interpolator(ctx: Context, c: Node):
    ctx.check_attrs(c, required=("name", "class"))
    name, cls = c.get("name", ""), c.get("class", "")
    if cls != "PositionInterpolator":
        ctx.err(f"interpolator '{name}': class '{cls}' is not supported; nauscat runs PositionInterpolator",
                c.attr_loc("class"), demotable=True)
        return None
    keys: dict[float, tuple] = {}
    for frames in ctx.items(c, "keyFrames", check=False):
        ctx.check_attrs(frames)
        for k in ctx.items(frames, "keyFrame", check=False):
            ctx.check_attrs(k, required=("key",), allowed=("x", "y", "z", "w"))
            value = tuple(float(ctx.number(k, a, "float", 0.0) or 0.0) for a in ("x", "y", "z", "w"))
            keys[float(ctx.number(k, "key", "float", 0.0) or 0.0)] = value  # a repeated key: the last wins
    if len(keys) < 2:
        ctx.warn(f"interpolator '{name}' has {len(keys)} key frame(s): it sends nothing (values are "
                 "interpolated between two keys)", c.loc)
    return m.Interpolator(name, tuple(sorted(keys.items())), c.loc)


def _kind_of(name: str, kinds: dict) -> str | None:
    return next((k for k in ("TimeSensor", "ProximitySensor", "interpolator", "camera") if name in kinds[k]), None)


def _check_route(ctx: Context, c: Node, route: m.Route, kinds: dict) -> bool:
    sender_kind = _kind_of(route.sender, kinds)
    supported = "; ".join(f"{k[0]} {k[1]} -> {'|'.join(v)}" for k, v in ROUTES.items())
    if sender_kind is None:
        known = [n for k in ("sensor", "interpolator", "camera") for n in kinds[k]]
        ctx.err(f"route '{route.name}': sender '{route.sender}' is no sensor, interpolator or camera of this project "
                f"({', '.join(known) or 'none defined'}); nauscat runs the routes {supported}", c.attr_loc("sender"),
                demotable=True)
        return False
    sends = [event for kind, event in ROUTES if kind == sender_kind]
    if route.event_out not in sends and route.event_in in sends:
        ctx.warn(f"route '{route.name}': {sender_kind} '{route.sender}' never sends {route.event_out} (it sends "
                 f"{', '.join(sends)}): eventOut and eventIn look swapped, so the route never fires, as in Nau3D "
                 "(a route listens for eventOut)", c.loc)
        return False
    target = ROUTES.get((sender_kind, route.event_out), {})
    if route.event_in not in target:
        ctx.err(f"route '{route.name}': {sender_kind} {route.event_out} -> {route.event_in} is not supported; "
                f"nauscat runs the routes {supported}", c.loc, demotable=True)
        return False
    receiver_kind = target[route.event_in]
    if route.receiver not in kinds[receiver_kind]:
        ctx.err(f"route '{route.name}': receiver '{route.receiver}' is no {receiver_kind} of this project; "
                f"{receiver_kind}s: {', '.join(kinds[receiver_kind]) or '(none)'}", c.attr_loc("receiver"))
        return False
    return True
