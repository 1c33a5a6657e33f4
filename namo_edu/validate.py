"""An independent check of a plan, from the scenario and plan files alone (design §4.3).

It shares nothing with the planners' bookkeeping: it reads the files, rebuilds every
polygon from ``final_obstacles`` and checks, with its own geometry,

* that every final object is the scenario's object moved rigidly (and fixed ones not at all);
* the paper's three end-state conditions (Sec. III): (1) no two objects intersect,
  (2) every object is inside the walls, (3) objects are stationary — a fresh simulation of
  the final state, with no pusher, moves nothing;
* for a straight-line plan, that the corridor is the scenario's path rectangle (as wide
  as the robot under the ``corridor = body`` reading), inside the room, spans the start
  and goal zones (first and last 2 cm of x) and is clear;
* for a plan with a robot path, that the path runs from the start to the goal (under the
  ``endpoints = sampled`` reading: from a pose in the start zone to one in the goal zone)
  and the full-size body, densely interpolated along it, touches no final object and stays
  in the room.

Whatever the reading a plan was made under (design §1.1), the robot's motion is checked
as it is: continuously, at full size.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import shapely

from .files import PLAN_FORMAT, parse_json_text, read_text
from .model import NamoError, Obstacle, Pose, Scenario
from .polygon import AREA_EPS, Point, polygon_signed_area, rectangle
from .se2 import ZONE, wrap

TOUCH = 0.01  # resting contacts sit at most this far (cm) inside each other or a wall
PATH_STEP = 0.05  # densest spacing (cm) at which the robot body is checked along a path
ANGLE_STEP = math.radians(2.0)


class PlanFileError(NamoError):
    """A plan file that cannot be read, or that belongs to another scenario.

    Also raised for a plan document of the wrong shape (a missing key, a value of the
    wrong type). Takes the arguments of :class:`~namo_edu.model.NamoError`.
    """


@dataclass(frozen=True, slots=True)
class Validation:
    """``ok`` and, where not, one line per violated condition.

    Parameters
    ----------
    ok
        True when every check passed.
    problems
        One line per violated condition.
    checked
        What was checked, one line each (the ``namo-edu validate`` report).
    """

    ok: bool
    problems: tuple[str, ...]
    checked: tuple[str, ...]


def _num(v: Any, source: str, fld: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(float(v)):
        raise PlanFileError(source, fld, f"must be a finite number, got {v!r}")
    return float(v)


def _key(d: dict[str, Any], key: str, source: str, fld: str) -> Any:
    """``d[key]``, or a PlanFileError naming ``fld`` if the key is missing."""
    if key not in d:
        raise PlanFileError(source, fld, "missing required key")
    return d[key]


def _points(v: Any, source: str, fld: str) -> list[Point]:
    if not isinstance(v, list) or len(v) < 3:
        raise PlanFileError(source, fld, "must be a list of at least 3 [x, y] points")
    out = []
    for k, p in enumerate(v):
        if not isinstance(p, list) or len(p) != 2:
            raise PlanFileError(source, f"{fld}[{k}]", "must be [x, y]")
        out.append((_num(p[0], source, f"{fld}[{k}][0]"), _num(p[1], source, f"{fld}[{k}][1]")))
    return out


def load_plan(path: str | os.PathLike[str], scenario: Scenario) -> dict[str, Any]:
    """Read a plan file and check its shape and that it is for ``scenario``.

    Parameters
    ----------
    path
        A ``namo-edu/plan@1`` file.
    scenario
        The scenario it must be for.

    Returns
    -------
    dict
        The plan document, ready for :func:`validate_plan`.

    Raises
    ------
    PlanFileError
        If the file cannot be read or is not JSON, or as :func:`check_plan_document`.
    """
    source = str(path)
    data = parse_json_text(read_text(path, PlanFileError), source, PlanFileError)
    return check_plan_document(data, scenario, source)


def check_plan_document(data: Any, scenario: Scenario, source: str = "<plan>") -> dict[str, Any]:
    """Check a decoded plan document's shape, and that it is for ``scenario``.

    Only the shape: the keys, the types, finite numbers, pushes and final objects that
    name objects of the scenario. Whether the plan is right is :func:`validate_plan`'s
    question.

    Parameters
    ----------
    data
        The decoded JSON document.
    scenario
        The scenario it must be for (same name).
    source
        Where it came from, for error messages.

    Returns
    -------
    dict
        ``data``, unchanged.

    Raises
    ------
    PlanFileError
        For the first problem, naming its field.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> check_plan_document({"format": "namo-edu/plan@1"}, scenarios.fig3_scene(), "plan.json")
    Traceback (most recent call last):
    ...
    namo_edu.validate.PlanFileError: plan.json: scenario: missing required key
    """
    if not isinstance(data, dict):
        raise PlanFileError(source, "", "must be a JSON object")
    if data.get("format") != PLAN_FORMAT:
        raise PlanFileError(source, "format",
                            f"must be {PLAN_FORMAT!r}, got {data.get('format')!r}")
    for key in ("scenario", "planner", "success", "pushes", "final_obstacles"):
        _key(data, key, source, key)
    if data["scenario"] != scenario.name:
        raise PlanFileError(source, "scenario",
                            f"plan is for scenario {data['scenario']!r}, not {scenario.name!r}")
    if not isinstance(data["planner"], str):
        raise PlanFileError(source, "planner", f"must be a planner's name, got {data['planner']!r}")
    if not isinstance(data["success"], bool):
        raise PlanFileError(source, "success", "must be true or false")
    _check_pushes(data["pushes"], scenario, source)
    _check_final_obstacles(data["final_obstacles"], source)
    if "corridor" in data:
        _check_corridor(data["corridor"], source)
    _check_stats_and_reading(data, source)
    _check_robot_path(data.get("robot_path", []), source)
    return data


def _check_pushes(pushes: Any, scenario: Scenario, source: str) -> None:
    """``pushes``: a list of ``{object, angle, …}`` that name objects of ``scenario``."""
    if not isinstance(pushes, list):
        raise PlanFileError(source, "pushes", "must be a list")
    for i, p in enumerate(pushes):
        if not isinstance(p, dict):
            raise PlanFileError(source, f"pushes[{i}]", "must be an object {object, angle, distance, level}")
        if not isinstance(_key(p, "object", source, f"pushes[{i}].object"), str):
            raise PlanFileError(source, f"pushes[{i}].object", "must name an object")
        if p["object"] not in scenario.names:
            raise PlanFileError(source, f"pushes[{i}].object", f"no object {p['object']!r} in the scenario")
        _num(_key(p, "angle", source, f"pushes[{i}].angle"), source, f"pushes[{i}].angle")


def _check_final_obstacles(finals: Any, source: str) -> None:
    """``final_obstacles``: a list of ``{name, vertices}``, each name once."""
    if not isinstance(finals, list):
        raise PlanFileError(source, "final_obstacles", "must be a list")
    seen: set[str] = set()
    for i, o in enumerate(finals):
        if not isinstance(o, dict):
            raise PlanFileError(source, f"final_obstacles[{i}]", "must be an object {name, vertices}")
        if not isinstance(_key(o, "name", source, f"final_obstacles[{i}].name"), str):
            raise PlanFileError(source, f"final_obstacles[{i}].name", "must be a string")
        if o["name"] in seen:
            raise PlanFileError(source, f"final_obstacles[{i}].name", f"{o['name']!r} is listed twice")
        seen.add(o["name"])
        vertices = _key(o, "vertices", source, f"final_obstacles[{i}].vertices")
        _points(vertices, source, f"final_obstacles[{i}].vertices")


def _check_corridor(c: Any, source: str) -> None:
    """``corridor``: the straight-line planner's ``{center, angle, length, width}``."""
    if not isinstance(c, dict):
        raise PlanFileError(source, "corridor", "must be an object")
    center = _key(c, "center", source, "corridor.center")
    if not isinstance(center, list) or len(center) != 2:
        raise PlanFileError(source, "corridor.center", "must be [x, y]")
    for k in range(2):
        _num(center[k], source, f"corridor.center[{k}]")
    for key in ("angle", "length", "width"):
        _num(_key(c, key, source, f"corridor.{key}"), source, f"corridor.{key}")


def _check_stats_and_reading(data: dict[str, Any], source: str) -> None:
    """The optional ``stats`` (its ``reason`` a string) and ``reading`` (known switch values)."""
    stats = data.get("stats", {})
    if not isinstance(stats, dict):
        raise PlanFileError(source, "stats", f"must be an object, got {stats!r}")
    if "reason" in stats and not isinstance(stats["reason"], str):
        raise PlanFileError(source, "stats.reason", f"must be a string, got {stats['reason']!r}")
    reading = data.get("reading", {})
    if not isinstance(reading, dict):
        raise PlanFileError(source, "reading", "must be an object (the switches of design §1.1)")
    for key, allowed in (("endpoints", ("fixed", "sampled")), ("corridor", ("path", "body"))):
        if key in reading and reading[key] not in allowed:
            raise PlanFileError(source, f"reading.{key}",
                                f"must be one of {', '.join(allowed)}, got {reading[key]!r}")


def _check_robot_path(path: Any, source: str) -> None:
    """``robot_path``: a list of ``[x, y, theta]``."""
    if not isinstance(path, list):
        raise PlanFileError(source, "robot_path", "must be a list of [x, y, theta]")
    for i, q in enumerate(path):
        if not isinstance(q, list) or len(q) != 3:
            raise PlanFileError(source, f"robot_path[{i}]", "must be [x, y, theta]")
        for k in range(3):
            _num(q[k], source, f"robot_path[{i}][{k}]")


def _rigid_problem(original: Obstacle, final: list[Point]) -> str | None:
    """Why ``final`` is not ``original`` moved rigidly (same vertices, same distances)."""
    a = list(original.vertices)
    if len(a) != len(final):
        return f"{original.name} has {len(final)} vertices, not {len(a)}"
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            da = math.dist(a[i], a[j])
            db = math.dist(final[i], final[j])
            if abs(da - db) > 1e-6 * max(1.0, da):
                return (f"{original.name} changed shape (its vertices {i}-{j} are "
                        f"{db:.6f} apart, not {da:.6f})")
    sa, sf = polygon_signed_area(a), polygon_signed_area(final)
    if abs(abs(sf) - abs(sa)) > 1e-6 * max(1.0, abs(sa)):
        return f"{original.name} changed area"
    if sa * sf < 0:
        return f"{original.name} was mirrored: a rigid motion keeps the order of its vertices"
    return None


def _depth(a: list[Point], b: list[Point]) -> float:
    """Penetration depth of two convex polygons: the least overlap over all SAT axes."""
    best = math.inf
    for poly in (a, b):
        for i in range(len(poly)):
            (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
            nx, ny = y1 - y0, x0 - x1
            norm = math.hypot(nx, ny)
            if norm == 0:
                continue
            pa = [(x * nx + y * ny) / norm for x, y in a]
            pb = [(x * nx + y * ny) / norm for x, y in b]
            best = min(best, min(max(pa), max(pb)) - max(min(pa), min(pb)))
    return best


def validate_plan(scenario: Scenario, data: dict[str, Any], *, stationary: bool = True) -> Validation:
    """Re-check a plan document against its scenario; see the module docstring.

    Parameters
    ----------
    scenario
        The scenario.
    data
        A plan document that passed :func:`check_plan_document`.
    stationary
        Also check the paper's condition 3 (objects are stationary) by simulating the
        final state for 1 s with no pusher; only when every other object check passed.

    Returns
    -------
    Validation
        ``ok``, the problems found and what was checked. A plan that reports no success
        is not valid.

    Examples
    --------
    A straight-line "plan" whose corridor runs over two objects:

    >>> from namo_edu import scenarios
    >>> from namo_edu.files import obstacles_to_list
    >>> scene = scenarios.fig3_scene()
    >>> doc = {"format": "namo-edu/plan@1", "scenario": "fig3", "planner": "straight",
    ...        "success": True, "pushes": [],
    ...        "corridor": {"center": [9.5, 4.0], "angle": 0.0, "length": 17.5, "width": 1.5},
    ...        "robot_path": [[0.75, 4.0, 0.0], [18.25, 4.0, 0.0]],
    ...        "final_obstacles": obstacles_to_list(scene, scene.initial_state())}
    >>> report = validate_plan(scene, check_plan_document(doc, scene), stationary=False)
    >>> report.ok
    False
    >>> for line in report.problems:
    ...     print(line)
    corridor is not clear: o11 overlaps it (3.7500 cm²)
    corridor is not clear: o13 overlaps it (3.7500 cm²)
    """
    problems: list[str] = []
    checked: list[str] = []
    if not data["success"]:
        reason = (data.get("stats") or {}).get("reason", "no reason given")
        return Validation(False, (f"the plan reports no success ({reason})",), ())
    finals = {o["name"]: [(float(x), float(y)) for x, y in o["vertices"]] for o in data["final_obstacles"]}
    missing = [n for n in scenario.names if n not in finals]
    extra = [n for n in finals if n not in scenario.names]
    if missing or extra:
        problems.append(f"final_obstacles do not match the scenario (missing {missing}, unknown {extra})")
        return Validation(False, tuple(problems), ())
    polys = [finals[o.name] for o in scenario.obstacles]
    for o, final in zip(scenario.obstacles, polys, strict=True):
        why = _rigid_problem(o, final)
        if why:
            problems.append(why)
        if not o.movable and max(math.dist(p, q) for p, q in zip(o.vertices, final, strict=True)) > 1e-9:
            problems.append(f"{o.name} cannot be pushed, but it moved")
    checked.append("objects moved rigidly")
    # Sec. III condition 1: no objects intersect.
    for i in range(len(polys)):
        for j in range(i + 1, len(polys)):
            d = _depth(polys[i], polys[j])
            if d > TOUCH:
                problems.append(f"condition 1: {scenario.obstacles[i].name} and "
                                f"{scenario.obstacles[j].name} overlap ({d:.4f} cm deep)")
    checked.append("condition 1: no objects intersect")
    # Sec. III condition 2: objects are within the room walls.
    x0, y0, x1, y1 = scenario.room
    for o, poly in zip(scenario.obstacles, polys, strict=True):
        out = max(max(x0 - x, x - x1, y0 - y, y - y1) for x, y in poly)
        if out > TOUCH:
            problems.append(f"condition 2: {o.name} is {out:.4f} cm outside the room")
    checked.append("condition 2: objects inside the walls")
    # Sec. III condition 3: objects are stationary.
    if stationary and not problems:
        drift = _drift(scenario, polys)
        if drift is not None:
            problems.append(drift)
        checked.append("condition 3: objects stationary")
    obstacles = [shapely.Polygon(p) for p in polys]
    room = shapely.box(x0, y0, x1, y1)
    reading = data.get("reading", {})
    if "corridor" in data:
        width = scenario.robot.width if reading.get("corridor") == "body" else scenario.path.width
        problems.extend(_corridor_problems(scenario, data["corridor"], obstacles, room, width))
        checked.append("corridor clear, in the room, spanning the zones")
        problems.extend(_ends_problems(data["corridor"], data.get("robot_path", [])))
    elif data.get("robot_path"):
        sampled = reading.get("endpoints") == "sampled"
        problems.extend(_path_problems(scenario, data["robot_path"], obstacles, room, sampled))
        checked.append("robot path collision-free at full size")
    if "corridor" not in data and not data.get("robot_path"):
        problems.append("the plan has neither a corridor nor a robot path")
    return Validation(not problems, tuple(problems), tuple(checked))


def _drift(scenario: Scenario, polys: list[list[Point]]) -> str | None:
    from .physics import World

    objects = tuple(Obstacle(o.name, tuple(p), o.movable)
                    for o, p in zip(scenario.obstacles, polys, strict=True))
    final = Scenario(scenario.name, scenario.room, objects, scenario.start, scenario.goal,
                     scenario.robot, scenario.path, scenario.pusher)
    world = World(final)
    start = final.initial_state()
    after = world.settle(start, 60)
    worst, name = 0.0, ""
    for o, p, q in zip(final.obstacles, start.poses, after.poses, strict=True):
        d = math.hypot(p.x - q.x, p.y - q.y)
        if d > worst:
            worst, name = d, o.name
    if worst > TOUCH:
        return f"condition 3: {name} moves by itself ({worst:.4f} cm in 1 s): the state is not at rest"
    return None


def _corridor_problems(scenario: Scenario, c: dict[str, Any], obstacles: list[shapely.Polygon],
                       room: shapely.Polygon, want_width: float) -> list[str]:
    out = []
    cx, cy = float(c["center"][0]), float(c["center"][1])
    angle, length, width = float(c["angle"]), float(c["length"]), float(c["width"])
    if abs(length - scenario.path.length) > 1e-9 or abs(width - want_width) > 1e-9:
        out.append(f"corridor is {length:g} × {width:g} cm, not the reading's path "
                   f"{scenario.path.length:g} × {want_width:g}")
    rect = shapely.Polygon(rectangle(Pose(cx, cy, angle), length, width))
    if not room.buffer(1e-9).covers(rect):
        out.append("corridor leaves the room")
    ux = math.cos(angle)
    ends = sorted([cx - ux * length / 2, cx + ux * length / 2])
    x0, _, x1, _ = scenario.room
    if not (x0 - 1e-9 <= ends[0] <= x0 + ZONE + 1e-9):
        out.append(f"corridor starts at x = {ends[0]:.3f}, outside the start zone [{x0:g}, {x0 + ZONE:g}]")
    if not (x1 - ZONE - 1e-9 <= ends[1] <= x1 + 1e-9):
        out.append(f"corridor ends at x = {ends[1]:.3f}, outside the goal zone [{x1 - ZONE:g}, {x1:g}]")
    for o, poly in zip(scenario.obstacles, obstacles, strict=True):
        a = rect.intersection(poly).area
        if a > AREA_EPS:
            out.append(f"corridor is not clear: {o.name} overlaps it ({a:.4f} cm²)")
    return out


def _ends_problems(c: dict[str, Any], path: list[list[float]]) -> list[str]:
    """A straight-line plan's robot path is the corridor's two ends (design §4.2)."""
    if not path:
        return ["robot_path is missing: a straight-line plan gives the corridor's two ends"]
    cx, cy, a, h = float(c["center"][0]), float(c["center"][1]), float(c["angle"]), float(c["length"]) / 2
    want = [(cx - math.cos(a) * h, cy - math.sin(a) * h), (cx + math.cos(a) * h, cy + math.sin(a) * h)]
    got = [(float(q[0]), float(q[1])) for q in path]
    if len(got) != 2 or any(math.dist(p, q) > 1e-6 for p, q in zip(want, got, strict=True)):
        return ["robot_path is not the corridor's two ends"]
    return []


def _path_problems(scenario: Scenario, path: list[list[float]], obstacles: list[shapely.Polygon],
                   room: shapely.Polygon, sampled: bool = False) -> list[str]:
    out = []
    poses = [Pose(float(x), float(y), float(t)) for x, y, t in path]
    start, goal = scenario.start, scenario.goal
    x0, _, x1, _ = scenario.room
    for name, want, got in (("start", start, poses[0]), ("goal", goal, poses[-1])):
        verb = "start" if name == "start" else "end"
        if sampled:  # reading endpoints = sampled: the plan's own start and goal, in the zones
            lo, hi = (x0, x0 + ZONE) if name == "start" else (x1 - ZONE, x1)
            if not lo - 1e-9 <= got.x <= hi + 1e-9:
                out.append(f"robot path does not {verb} in the {name} zone (x = {got.x:.3f}, "
                           f"not in [{lo:g}, {hi:g}])")
        elif math.hypot(want.x - got.x, want.y - got.y) > 1e-6 or abs(wrap(want.theta - got.theta)) > 1e-6:
            out.append(f"robot path does not {verb} at the {name} pose")
    r = scenario.robot
    union = shapely.union_all(obstacles)
    shapely.prepare(union)
    for a, b in zip(poses, poses[1:], strict=False):
        n = max(1, math.ceil(max(math.hypot(b.x - a.x, b.y - a.y) / PATH_STEP,
                                 abs(wrap(b.theta - a.theta)) / ANGLE_STEP)))
        for k in range(n + 1):
            t = k / n
            q = Pose(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * wrap(b.theta - a.theta))
            body = shapely.Polygon(rectangle(q, r.length, r.width))
            if not room.buffer(1e-9).covers(body):
                out.append(f"the robot leaves the room at ({q.x:.3f}, {q.y:.3f})")
                return out
            if union.intersects(body) and union.intersection(body).area > AREA_EPS:
                hit = [o.name for o, p in zip(scenario.obstacles, obstacles, strict=True)
                       if p.intersection(body).area > AREA_EPS]
                out.append(f"the robot hits {', '.join(hit)} at ({q.x:.3f}, {q.y:.3f}, {q.theta:.3f})")
                return out
    return out
