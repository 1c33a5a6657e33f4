"""Benchmark of the push simulation and the vectorised collision check.

Every figure is a ratio against a baseline measured in the same run (these machines are
noisy):

1. ``push / bare``: a :meth:`World.simulate_push` against the bare pymunk stepping the same
   push needs — the same space settings (dt, iterations, no sleeping, spatial hash), the
   same bodies and friction joints, the pusher placed and driven for the same number of
   steps with ``Space.step``, no handlers, no bookkeeping. Target ≤ 1.3.
2. ``restore / push``: restoring a state into the live space against one push. Target < 5 %.
3. pushes of 5 cm per second with the default settings at 43 % clutter. Target ≥ 500.
4. ``shapely / vectorised``: a shapely prepared-geometry check of the robot rectangle
   against all objects and walls, per pose, against :class:`CollisionChecker`. Target ≥ 10.

Run: ``python benchmarks/bench_physics.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
import pymunk
import shapely
from pymunk._chipmunk import lib

from namo_edu import Push, scenarios
from namo_edu.geometry import CollisionChecker, robot_body, room_polygon
from namo_edu.physics import PhysicsSettings, World, _mean_radius


def bare_space(
    scene: scenarios.Scenario, s: PhysicsSettings
) -> tuple[pymunk.Space, list[pymunk.Body], pymunk.Body]:
    """The same physical world in plain pymunk: no handlers, no bookkeeping."""
    space = pymunk.Space()
    space.iterations = s.iterations
    space.collision_slop = s.collision_slop
    space.collision_bias = s.collision_bias
    dim = math.sqrt(sum(o.area for o in scene.obstacles) / len(scene.obstacles))
    space.use_spatial_hash(dim, 200)
    x0, y0, x1, y1 = scene.room
    t = 10.0
    for a, b, c, d in [(x0 - t, y0 - t, x0, y1 + t), (x1, y0 - t, x1 + t, y1 + t),
                       (x0 - t, y0 - t, x1 + t, y0), (x0 - t, y1, x1 + t, y1 + t)]:
        space.add(pymunk.Poly(space.static_body, [(a, b), (c, b), (c, d), (a, d)]))
    bodies = []
    for o in scene.obstacles:
        local = list(o.local_vertices)
        mass = s.density * o.area
        body = pymunk.Body(mass, pymunk.moment_for_poly(mass, local))
        body.position = o.centroid
        shape = pymunk.Poly(body, local)
        shape.friction = s.contact_friction
        pivot = pymunk.PivotJoint(space.static_body, body, (0, 0), (0, 0))
        pivot.max_bias = 0
        pivot.max_force = s.floor_friction * mass * s.gravity
        gear = pymunk.GearJoint(space.static_body, body, 0, 1)
        gear.max_bias = 0
        gear.max_force = s.floor_friction * mass * s.gravity * _mean_radius(tuple(local))
        space.add(body, shape, pivot, gear)
        bodies.append(body)
    pusher = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    shape = pymunk.Poly.create_box(pusher, (scene.pusher.depth, scene.pusher.width))
    shape.friction = s.contact_friction
    space.add(pusher, shape)
    pusher.position = (x0 - 100, y0 - 100)
    return space, bodies, pusher


def bench_push(repeats: int) -> dict[str, float]:
    scene = scenarios.paper_room(0.43, 0, layout="grid")
    s = PhysicsSettings()
    world = World(scene, s)
    start = scene.initial_state()
    pushes = [Push(o.name, k * math.pi / 12, 5.0) for o in scene.obstacles for k in range(24)]
    plan = []  # (push, pusher start, push steps, total steps)
    for p in pushes:
        out = world.simulate_push(start, p)
        if out.status == "infeasible":
            continue
        f0 = out.frames[0].pusher
        assert f0 is not None
        push_steps = round(out.distance / (s.speed * s.dt))
        plan.append((p, f0, push_steps, world.steps_taken))
    space, bodies, pusher = bare_space(scene, s)
    init = [(b.position, b.angle) for b in bodies]

    def ours() -> float:
        t = time.perf_counter()
        for p, *_ in plan:
            world.simulate_push(start, p)
        return time.perf_counter() - t

    def bare() -> float:
        t = time.perf_counter()
        for p, f0, n_push, n_total in plan:
            for b, (pos, ang) in zip(bodies, init, strict=True):
                b.position, b.angle, b.velocity, b.angular_velocity = pos, ang, (0, 0), 0
            pusher.position, pusher.angle = (f0.x, f0.y), f0.theta
            pusher.velocity = (s.speed * math.cos(p.angle), s.speed * math.sin(p.angle))
            for _ in range(n_push):
                lib.cpSpaceStep(space._space, s.dt)
            pusher.velocity, pusher.position = (0, 0), (-100, -100)
            for _ in range(n_total - n_push):
                lib.cpSpaceStep(space._space, s.dt)
        return time.perf_counter() - t

    ratios, rest, rates = [], [], []
    for _ in range(repeats):
        a, b = ours(), bare()
        ratios.append(a / b)
        rates.append(len(plan) / a)
        # restore cost: the clean-up after a real push, timed alone
        t_rest = 0.0
        for p, *_ in plan[:40]:
            world.simulate_push(start, p)
            t0 = time.perf_counter()
            world.restore(start)
            t_rest += time.perf_counter() - t0
        rest.append((t_rest / 40) / (a / len(plan)))
    return {
        "feasible pushes": len(plan),
        "steps per push": statistics.mean(n for *_, n in plan),
        "push / bare": statistics.median(ratios),
        "restore / push": statistics.median(rest),
        "pushes per second": statistics.median(rates),
    }


def bench_collision(repeats: int) -> dict[str, float]:
    scene = scenarios.paper_room(0.43, 0, layout="grid")
    state = scene.initial_state()
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = scene.room
    n = 2000
    q = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n), rng.uniform(-math.pi, math.pi, n)])
    checker = CollisionChecker(scene, state)
    # The check a user would write with shapely: prepared union of objects, room containment.
    obstacles = shapely.union_all([shapely.Polygon(p) for p in scene.polygons(state)])
    shapely.prepare(obstacles)
    room = room_polygon(scene.room)
    shapely.prepare(room)
    from namo_edu.model import Pose

    def with_shapely() -> tuple[float, list[bool]]:
        t = time.perf_counter()
        out = []
        for x, y, th in q:
            body = robot_body(Pose(float(x), float(y), float(th)), scene.robot)
            out.append(bool(not room.contains(body) or obstacles.intersects(body)
                            and obstacles.intersection(body).area > 1e-9))
        return (time.perf_counter() - t) / n, out

    def vectorised() -> tuple[float, list[bool]]:
        t = time.perf_counter()
        out = checker.collides(q, scene.robot.length, scene.robot.width)
        return (time.perf_counter() - t) / n, out.tolist()

    ratios, per_pose_s, per_pose_v = [], [], []
    for _ in range(repeats):
        ts, a = with_shapely()
        tv, b = vectorised()
        assert a == b, "the two checks disagree"
        ratios.append(ts / tv)
        per_pose_s.append(ts)
        per_pose_v.append(tv)
    return {
        "shapely µs/pose": statistics.median(per_pose_s) * 1e6,
        "vectorised µs/pose": statistics.median(per_pose_v) * 1e6,
        "shapely / vectorised": statistics.median(ratios),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    targets = {"push / bare": ("<=", 1.3), "restore / push": ("<", 0.05),
               "pushes per second": (">=", 500), "shapely / vectorised": (">=", 10)}
    results = {**bench_push(args.repeats), **bench_collision(args.repeats)}
    for k, v in results.items():
        mark = ""
        if k in targets:
            op, lim = targets[k]
            ok = {"<=": v <= lim, "<": v < lim, ">=": v >= lim}[op]
            mark = f"   target {op} {lim}: {'ok' if ok else 'MISSED'}"
        print(f"{k:>22}: {v:10.3f}{mark}")


if __name__ == "__main__":
    main()
