"""Physics: with its Chipmunk shim :mod:`namo_edu._chipmunk`, the only module that imports pymunk.

A :class:`World` is one live pymunk space for a scenario: the room's walls, every object
as a body with top-down floor friction, and the 1 × 4 cm kinematic pusher ``O_g``.
:meth:`World.simulate_push` performs the paper's linear push ``u = (O_j, φ, d)``
(Sec. III and V), in four phases (``_place``, ``_drive``, ``_settle``, ``_read``):

* the pusher is placed at the centre of mass of ``O_j`` oriented φ and backed off along
  φ − π until it no longer overlaps ``O_j``; if it then overlaps another object or a wall,
  the push is **infeasible**;
* it is driven along φ at constant velocity ε until
  (1) any object collides with a wall or an object that cannot be pushed (**blocked**),
  (2) ``O_j`` no longer overlaps the region to clear (**cleared**), or
  (3) the distance cap is reached (**capped**, ours; the ``push cap`` reading of design
  §1.1 can switch it off);
* then the space is stepped until every body is stationary (the paper's condition 3).

The ``contact rule`` reading (design §1.1, :attr:`PhysicsSettings.contact`) decides what an
object–object contact does: under ``"chain"`` the push goes on and shoves the other object
along; under ``"stop"`` the push also ends when ``O_j`` first touches another object, the
blocking object (Sec. IV-B: "we detect any object O_j that blocks the motion of o13").

Floor friction (design §1): every body is tied to the static body by a ``PivotJoint`` and a
``GearJoint`` with ``max_bias = 0`` whose ``max_force`` is the Coulomb friction force
μ·m·g and its rotational counterpart μ·g·∫r dm.

Determinism: a state is restored into the same live space in place, and the outcome of a
push depends on its inputs only, bit for bit. Chipmunk keeps hidden solver state between
steps (cached contact impulses, constraint impulses, bias velocities); after each push
the world clears exactly that state for the bodies that took part in it, through
:mod:`namo_edu._chipmunk` — Chipmunk's C functions, or pymunk's public API where those are
unusable (or ``NAMO_EDU_PURE_PYMUNK=1``), with the same outcomes bit for bit.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pymunk
import shapely
from shapely.geometry.base import BaseGeometry

from . import _chipmunk
from .model import (
    AREA_EPS,
    Frame,
    NamoError,
    Point,
    Pose,
    Push,
    PushOutcome,
    PushStatus,
    Scenario,
    WorldState,
    place_points,
    polygons_overlap,
    rectangle,
)

# Collision types.
_OBJ, _OBJ_REST, _PUSHED, _PUSHED_REST, _IMMOVABLE, _PUSHER, _REGION = range(1, 8)
_OBJECT_TYPES = (_OBJ, _OBJ_REST, _PUSHED, _PUSHED_REST)
_TYPE_FOR = {  # (is the pushed object, rests against a wall) -> collision type
    (False, False): _OBJ, (False, True): _OBJ_REST, (True, False): _PUSHED, (True, True): _PUSHED_REST,
}
# Shape-filter categories.
_CAT_SOLID, _CAT_TARGET, _CAT_REGION = 1, 2, 4
_ALL = 0xFFFFFFFF
_REGION_FILTER = pymunk.ShapeFilter(categories=_CAT_REGION, mask=_CAT_TARGET)
_IMPULSE_EPS = 1e-9  # a contact that transmits more than this (g·cm/s) is a collision
_REST_DIST = 0.01  # an object this close to a wall at the start of a push rests against it
_ALONG = 1e-6  # contact rule "stop": a push with cos(φ, normal) up to this runs along a contact


class PushError(NamoError):
    """A push that cannot be simulated: an unknown object, a non-finite angle or distance."""


class PhysicsSettingsError(NamoError):
    """Impossible simulation settings: an unknown contact rule, a cap that is not positive.

    Raised when a :class:`PhysicsSettings` is made; takes the arguments of
    :class:`~namo_edu.model.NamoError`, the field being the setting's name.
    """


#: The values of the ``contact rule`` reading (design §1.1), today's first.
CONTACT_RULES = ("chain", "stop")


@dataclass(frozen=True, slots=True)
class PhysicsSettings:
    """Simulation parameters; the defaults are the tested ones.

    ``speed`` is the paper's constant pusher velocity ε (cm/s); ``max_distance`` the cap
    of termination rule (3) (None: no cap); ``contact`` the contact rule (design §1.1);
    ``frame_every`` how many steps between animation frames.

    Parameters
    ----------
    dt
        Time step (s).
    speed
        The pusher's constant velocity ε (cm/s), paper Sec. III.
    iterations
        Solver iterations per step.
    floor_friction
        Coulomb friction coefficient μ between every object and the floor (design §1).
    contact_friction
        Friction coefficient of the contacts between objects, walls and the pusher.
    gravity
        g (cm/s²); the world is seen from above, so it only sets the floor friction force.
    density
        Mass per area (g/cm²), equal for all objects (paper Sec. V).
    max_distance
        The cap (cm) of termination rule (3) for pushes that give none. None: reading
        ``push cap = none`` (design §1.1), no rule (3) — the paper's text has only rules (1)
        and (2), so a push runs until one of them ends it. A hard safety limit still ends
        it once the pusher has travelled the room's diagonal plus its own half-diagonal
        (:meth:`World.safety_limit`): it is then wholly outside the room and can push
        nothing more, so a push whose object slid off the pusher cannot run forever.
    settle_steps
        At most this many steps after the push for every body to come to rest.
    still_speed
        Speeds (cm/s, rad/s) below which a body counts as stationary.
    frame_every
        Steps between two animation frames.
    backoff_gap
        Extra gap (cm) between the pusher and ``O_j`` after backing off.
    collision_slop
        Overlap (cm) pymunk allows between resting shapes.
    collision_bias
        pymunk's collision bias: the fraction of an overlap left after one second.
    max_penetration
        Settling goes on while a contact is deeper than this (cm).
    moved_tolerance
        An object counts as moved beyond this (cm, rad).
    contact
        Reading ``contact rule`` (design §1.1): ``"chain"``, a push goes on through
        object–object contacts and stops by rule (1) only at a wall or an object that cannot
        be pushed; ``"stop"``, it also ends when the pushed object first touches another
        object, and that object is the blocking object — one reading of Sec. IV-B, "we
        detect any object O_j that blocks the motion of o13". See
        :meth:`World.simulate_push` for how ``"stop"`` treats a contact that exists when
        the push starts.

    Raises
    ------
    PhysicsSettingsError
        For a ``contact`` other than ``"chain"`` or ``"stop"``, or a ``max_distance`` that
        is neither None nor a positive number.

    Examples
    --------
    >>> PhysicsSettings(contact="stop", max_distance=None).contact
    'stop'
    >>> PhysicsSettings(contact="push")
    Traceback (most recent call last):
    ...
    namo_edu.physics.PhysicsSettingsError: PhysicsSettings: contact: must be one of chain, stop, got 'push'
    """

    dt: float = 1.0 / 60.0
    speed: float = 10.0
    iterations: int = 10
    floor_friction: float = 0.5
    contact_friction: float = 0.3
    gravity: float = 981.0
    density: float = 1.0
    max_distance: float | None = 10.0
    settle_steps: int = 240
    still_speed: float = 1e-3
    frame_every: int = 5
    backoff_gap: float = 1e-3
    collision_slop: float = 0.002
    collision_bias: float = 0.3**60  # 70 % of any overlap is pushed out per 1/60 s
    max_penetration: float = 0.0025  # settle until no contact is deeper than this
    moved_tolerance: float = 1e-3  # an object counts as moved beyond this (cm, rad)
    contact: str = "chain"

    def __post_init__(self) -> None:
        if self.contact not in CONTACT_RULES:
            raise PhysicsSettingsError("PhysicsSettings", "contact",
                                       f"must be one of {', '.join(CONTACT_RULES)}, got {self.contact!r}")
        cap = self.max_distance
        if cap is not None and (isinstance(cap, bool) or not isinstance(cap, int | float)
                                or not cap > 0):
            raise PhysicsSettingsError("PhysicsSettings", "max_distance",
                                       f"must be a positive distance (cm) or None, got {cap!r}")


class World:
    """One live pymunk space for ``scenario``; :meth:`simulate_push` runs pushes in it.

    Building the space is the slow part; a planner builds one world per run and passes
    :meth:`simulate_push` to the search as its ``simulate_fn``. Any state can be
    restored into it, and a push depends on its inputs only.

    Parameters
    ----------
    scenario
        The room, the objects (fixed ones become part of the static walls) and the pusher.
    settings
        Simulation parameters; :class:`PhysicsSettings` defaults if None.

    Examples
    --------
    >>> from namo_edu import scenarios
    >>> scene = scenarios.fig3_scene()
    >>> world = World(scene)
    >>> out = world.simulate_push(scene.initial_state(), Push("o13", -math.pi / 2))
    >>> out.status, out.blocking, out.moved
    ('blocked', 'wall', ('o13',))
    """

    def __init__(self, scenario: Scenario, settings: PhysicsSettings | None = None) -> None:
        self.scenario = scenario
        self.settings = s = settings or PhysicsSettings()
        self._cp = cp = _chipmunk.backend()
        self.space = space = self._new_space()
        self._persistence = int(space.collision_persistence)
        self._add_walls()
        self._movable = [o.movable for o in scenario.obstacles]
        self._bodies: list[pymunk.Body | None] = []
        self._shapes: list[pymunk.Poly] = []
        self._shape_index: dict[int, int] = {}
        joints = [self._add_object(i) for i in range(len(scenario.obstacles))]
        self._pusher, self._pusher_shape = self._add_pusher()
        self._types = [sh.collision_type for sh in self._shapes]
        self._radius = [
            max(math.hypot(x, y) for x, y in o.local_vertices) for o in scenario.obstacles
        ]
        self._geo_state: WorldState | None = None
        self._geo: tuple[list[tuple[Point, ...]], list[bool]] = ([], [])
        self._pushed = -1
        self._arm(set(), 0.0)
        # Contact rule "stop" (design §1.1): see _on_stop_pre_solve.
        self._stop_rule = s.contact == "stop"
        self._driving = False  # the pusher is driving (not withdrawn yet)
        self._opening = False  # the first step of a push: contacts found are the start's
        self._region: BaseGeometry | None = None
        self._region_shapes: list[pymunk.Poly] = []
        self._cspace = cp.space_ref(space)
        # The pusher is index len(objects): its shape is always flushed (_clean_up).
        self._joint_refs = [cp.joints_ref(space, js) for js in joints]
        self._body_refs = [None if b is None else cp.body_ref(b) for b in self._bodies] + [None]
        self._shape_refs = [cp.shape_ref(sh) for sh in (*self._shapes, self._pusher_shape)]
        self._install_handlers()
        self._no_hit = cp.shape_filter(0, 0)
        self._solid = cp.shape_filter(_CAT_SOLID, _ALL & ~_CAT_REGION)
        self._target = cp.shape_filter(_CAT_SOLID | _CAT_TARGET, _ALL)
        self._reset_filters()
        self._base: WorldState | None = scenario.initial_state()
        self._poses = list(self._base.poses)
        self._names = scenario.names
        self._last: tuple[WorldState, list[int]] | None = None
        self.steps_taken = 0
        """Steps of the last push (pushing and settling), for benchmarks."""

    # ------------------------------------------------------------------ building

    def _new_space(self) -> pymunk.Space:
        """An empty space with the settings' solver parameters and a spatial hash."""
        s, sc = self.settings, self.scenario
        space = self._cp.new_space(s.dt)
        space.iterations = s.iterations
        space.collision_slop = s.collision_slop
        space.collision_bias = s.collision_bias
        dim = max(1.0, math.sqrt(sum(o.area for o in sc.obstacles) / max(1, len(sc.obstacles))))
        space.use_spatial_hash(dim, 200)
        return space

    def _add_walls(self) -> None:
        """The room's four walls: 10 cm thick static boxes around it."""
        x0, y0, x1, y1 = self.scenario.room
        thick = 10.0
        walls = [
            (x0 - thick, y0 - thick, x0, y1 + thick), (x1, y0 - thick, x1 + thick, y1 + thick),
            (x0 - thick, y0 - thick, x1 + thick, y0), (x0 - thick, y1, x1 + thick, y1 + thick),
        ]
        for a, b, c, d in walls:
            self._add_static([(a, b), (c, b), (c, d), (a, d)])

    def _add_static(self, vertices: list[Point]) -> pymunk.Poly:
        """A wall-like shape on the static body: it cannot be pushed (rule (1) of Sec. IV-B)."""
        shape = pymunk.Poly(self.space.static_body, vertices)
        shape.collision_type = _IMMOVABLE
        shape.friction = self.settings.contact_friction
        self.space.add(shape)
        return shape

    def _add_object(self, i: int) -> tuple[pymunk.Constraint, ...]:
        """Object ``i``: a static shape if fixed, else a body with its floor friction joints."""
        s, obstacle, space = self.settings, self.scenario.obstacles[i], self.space
        if not obstacle.movable:
            self._shapes.append(self._add_static(list(obstacle.vertices)))
            self._bodies.append(None)
            return ()
        local = list(obstacle.local_vertices)
        # Mass and moment set on the body, so its centre of gravity is exactly the
        # origin of its frame: the friction pivot then acts on linear velocity only.
        mass = s.density * obstacle.area
        body = pymunk.Body(mass, pymunk.moment_for_poly(mass, local))
        shape = pymunk.Poly(body, local)
        shape.friction = s.contact_friction
        shape.collision_type = _OBJ
        body.position = obstacle.centroid
        space.add(body, shape)
        # Floor friction (design §1): Coulomb force μ·m·g, torque μ·g·∫r dm.
        pivot = pymunk.PivotJoint(space.static_body, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0
        pivot.max_force = s.floor_friction * mass * s.gravity
        gear = pymunk.GearJoint(space.static_body, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = s.floor_friction * mass * s.gravity * _mean_radius(tuple(local))
        space.add(pivot, gear)
        self._bodies.append(body)
        self._shapes.append(shape)
        self._shape_index[id(shape)] = i
        return pivot, gear

    def _add_pusher(self) -> tuple[pymunk.Body, pymunk.Poly]:
        """The kinematic pusher ``O_g`` (Sec. V), parked outside the room."""
        x0, y0, _, _ = self.scenario.room
        p = self.scenario.pusher
        pusher = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        shape = pymunk.Poly.create_box(pusher, (p.depth, p.width))
        shape.collision_type = _PUSHER
        shape.friction = self.settings.contact_friction
        self._park = (x0 - 100.0, y0 - 100.0)
        pusher.position = self._park
        self.space.add(pusher, shape)
        return pusher, shape

    def _arm(self, touched: set[int], angle: float) -> None:
        """Clear what the handlers record during a push; ``angle`` is its direction φ."""
        self._hit_wall = False
        self._first_blocker: int | None = None
        self._touched = touched
        self._region_contacts = 0
        self._resting: set[int] = set()  # objects O_j touched when the push started
        self._contact_stop: int | None = None  # the object O_j first touched ("stop")
        self._unstick: list[tuple[float, float, float]] = []  # (normal, depth) to undo
        self._push_dir = (math.cos(angle), math.sin(angle))  # the push direction φ as a unit vector
        self._pressed: int | None = None  # "stop": a resting object O_j set moving

    # ------------------------------------------------------------------ handlers

    def _install_handlers(self) -> None:
        on = self.space.on_collision
        for t in (_OBJ, _PUSHED):
            on(t, _IMMOVABLE, begin=self._on_wall_begin)
        for t in (_OBJ_REST, _PUSHED_REST):
            on(t, _IMMOVABLE, begin=self._on_rest_begin, post_solve=self._on_wall_solve)
        for a in (_PUSHED, _PUSHED_REST):
            for b in (_OBJ, _OBJ_REST):
                if self._stop_rule:  # contact rule "stop" (design §1.1)
                    on(a, b, begin=self._on_stop_begin, pre_solve=self._on_stop_pre_solve,
                       post_solve=self._on_pushed_solve)
                else:
                    on(a, b, begin=self._on_touch_begin, post_solve=self._on_pushed_solve)
            on(a, _REGION, begin=self._on_region_begin, separate=self._on_region_separate)
        for a in (_OBJ, _OBJ_REST):
            for b in (_OBJ, _OBJ_REST):
                on(a, b, begin=self._on_touch_begin)
        for t in _OBJECT_TYPES:
            on(_PUSHER, t, begin=self._on_touch_begin)

    def _index(self, shape: pymunk.Shape) -> int | None:
        return self._shape_index.get(id(shape))

    def _on_rest_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        slop = self.settings.collision_slop
        if any(-p.distance > slop for p in arbiter.contact_point_set.points):
            for shape in arbiter.shapes:  # it will be pushed out: track it
                i = self._index(shape)
                if i is not None:
                    self._touched.add(i)

    def _on_wall_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        self._hit_wall = True  # Sec. IV-B: push termination (1)

    def _on_wall_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        if arbiter.total_impulse.length > _IMPULSE_EPS:
            self._hit_wall = True  # termination (1) for an object that rested against a wall

    def _on_touch_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        for shape in arbiter.shapes:
            i = self._index(shape)
            if i is not None:
                self._touched.add(i)

    def _on_pushed_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        if self._first_blocker is not None or self._hit_wall:
            return
        if arbiter.total_impulse.length > _IMPULSE_EPS:
            for shape in arbiter.shapes:
                other = self._index(shape)
                if other is not None and other != self._pushed and not self._hit_wall:
                    self._first_blocker = other

    def _on_stop_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        self._on_touch_begin(arbiter, space, data)
        if not self._opening:  # a contact made after the start: no longer a resting one
            for shape in arbiter.shapes:
                i = self._index(shape)
                if i is not None and i != self._pushed:
                    self._resting.discard(i)

    def _on_stop_pre_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        """Contact rule "stop": end the push where ``O_j`` first touches another object.

        Sec. IV-B, "we detect any object O_j that blocks the motion of o13". Called before
        a contact of ``O_j`` with another object is solved, while the pusher drives:

        * a contact made during the push ends it at once: that object is the blocking
          object; the contact is not solved in that step (no impulse passes through it),
          and the overlap the step made is recorded, so that ``O_j`` can be left just
          touching the blocking object;
        * a contact that existed when the push started (the objects rest against each
          other) ends it the same way only if the push direction φ points into it (has a
          component along the contact normal towards the other object) — as an object
          resting against a wall stops a push under rule (1) only once it is pushed into
          it. A push along it or away from it goes on, and the contact is solved as usual
          (until ``O_j`` sets that object moving: :meth:`_resting_moved`).

        Once the pusher is withdrawn every contact is solved again: the world settles as
        after any stop.
        """
        if not self._driving:
            arbiter.process_collision = True  # settling: solve it as any other contact
            return
        a, b = arbiter.shapes
        other, sign = self._index(b), 1.0  # the normal points from shapes[0] to shapes[1]
        if other == self._pushed or other is None:
            other, sign = self._index(a), -1.0
        if other is None:
            return
        cps = arbiter.contact_point_set
        nx, ny = sign * cps.normal.x, sign * cps.normal.y  # O_j -> other
        if self._opening:
            self._resting.add(other)
        if other in self._resting:
            ux, uy = self._push_dir
            if ux * nx + uy * ny <= _ALONG:
                return  # pushed along it or away from it: the contact blocks nothing
        arbiter.process_collision = False  # while the pusher drives: no impulse through it
        if self._contact_stop is None:
            self._contact_stop = other
        depth = max((-p.distance for p in cps.points), default=0.0)
        if depth > 0.0:
            self._unstick.append((nx, ny, depth))

    def _resting_moved(self) -> None:
        """Contact rule "stop": has ``O_j`` set an object it rested against moving?

        A contact that existed when the push started and that the push direction does
        not point into is solved as usual (see :meth:`_on_stop_pre_solve`), but ``O_j``
        may still turn into that object. Once the object moves (faster than
        ``still_speed``: the contact has overcome its floor friction), ``O_j`` is pushing
        it, and the push ends there as for a new contact; what that last step gave the
        object is dropped (its velocity zeroed), so it is not shoved.
        """
        still = self.settings.still_speed
        for i in sorted(self._resting):
            body = self._bodies[i]
            if body is not None and (body.velocity.length > still or abs(body.angular_velocity) > still):
                self._contact_stop = self._pressed = i
                return

    def _on_region_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        self._region_contacts += 1

    def _on_region_separate(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        self._region_contacts -= 1

    # ------------------------------------------------------------------ state

    def state(self) -> WorldState:
        """The poses now in the space.

        Returns
        -------
        WorldState
            The object poses (the settled state of the last push, or the last restored).
        """
        return WorldState(tuple(self._poses))

    def restore(self, state: WorldState) -> None:
        """Put ``state`` into the live space in place: poses set, velocities zeroed.

        Only the bodies whose pose differs are touched. The space is always canonical
        between pushes (see ``_clean_up``), so setting poses is all it takes for a push
        to depend on its inputs only.

        Parameters
        ----------
        state
            A state of this world's scenario.
        """
        if state is self._base:
            return
        poses = self._poses
        targets = state.poses
        if self._last is not None and state is self._last[0]:
            changed: Iterable[int] = self._last[1]
        else:
            changed = [i for i, t in enumerate(targets) if poses[i] is not t and poses[i] != t]
        place, refs = self._cp.place, self._body_refs
        for i in changed:
            b = refs[i]
            if b is None:
                continue
            target = targets[i]
            place(b, target.x, target.y, target.theta)
            poses[i] = target
        self._base = state
        self._last = None

    def _clean_up(self, touched: Sequence[int]) -> None:
        """Leave the space canonical after a push: no hidden solver state anywhere.

        Chipmunk keeps state between steps that poses do not show: cached contacts with
        their accumulated impulses, the joints' accumulated impulses, bias velocities.
        Every cached contact involves a body the push touched (or the pusher), so one step
        in which those touch nothing (collision persistence 1) drops them all; their
        friction joints are made as new; their velocities and bias velocities zeroed;
        and they are put back at their settled poses.
        """
        cp, cs, s = self._cp, self._cspace, self.settings
        flushed = [self._shape_refs[i] for i in touched]
        flushed.append(self._shape_refs[-1])  # the pusher's
        for sh in flushed:
            cp.set_filter(sh, self._no_hit)
        cp.flush_step(cs, s.dt, s.iterations, self._persistence)  # its dynamics are thrown away
        for sh in flushed:
            cp.set_filter(sh, self._solid)
        if self._pushed >= 0:
            cp.set_filter(self._shape_refs[self._pushed], self._target)
        for i in touched:
            cp.renew_joints(cs, self._joint_refs[i])
            b = self._body_refs[i]
            if b is None:
                continue
            pose = self._poses[i]
            cp.halt(b)
            cp.place(b, pose.x, pose.y, pose.theta)

    def _reset_filters(self) -> None:
        """Every movable object and the pusher: solid, blind to the region's sensors."""
        for ref, body in zip(self._shape_refs, (*self._bodies, self._pusher), strict=True):
            if body is not None:
                self._cp.set_filter(ref, self._solid)

    def settle(self, state: WorldState, steps: int = 60) -> WorldState:
        """Step ``state`` with no pusher for ``steps`` steps and return where bodies are.

        A state that satisfies the paper's condition 3 (objects are stationary) comes back
        unchanged up to the contact slop; the plan validator uses this.

        Parameters
        ----------
        state
            The state to start from.
        steps
            Time steps to simulate (60 steps of 1/60 s: one second by default).

        Returns
        -------
        WorldState
            The poses after ``steps`` steps.
        """
        self.restore(state)
        cp = self._cp
        for _ in range(steps):
            cp.step(self._cspace, self.settings.dt)
        moved = []
        for i, b in enumerate(self._body_refs[: len(self._shapes)]):
            if b is None:
                continue
            pose = Pose(*cp.pose(b))
            if pose != self._poses[i]:
                moved.append(i)
            self._poses[i] = pose
        result = WorldState(tuple(self._poses))
        self._clean_up(moved)
        self._base = result
        self._last = (state, moved)
        return result

    # ------------------------------------------------------------------ region

    def _set_region(self, region: BaseGeometry | None) -> None:
        if region is self._region:
            return
        if self._region_shapes:
            self.space.remove(*self._region_shapes)
        self._region_shapes = []
        self._region = region
        if region is None:
            return
        static = self.space.static_body
        for piece in convex_pieces(region):
            shape = pymunk.Poly(static, piece)
            shape.sensor = True
            shape.collision_type = _REGION
            shape.filter = _REGION_FILTER
            self._region_shapes.append(shape)
        self.space.add(*self._region_shapes)

    # ------------------------------------------------------------------ the push

    @property
    def safety_limit(self) -> float:
        """The longest push (cm) when no cap applies (reading ``push cap = none``, design §1.1).

        The room's diagonal, plus the pusher's half-diagonal, plus 1 cm: the pusher starts
        inside the room, so after that far it lies wholly outside the room and can push
        nothing any more. Such a push ends ``capped``.

        Examples
        --------
        >>> from namo_edu import scenarios
        >>> round(World(scenarios.fig3_scene()).safety_limit, 2)  # 19 × 8 cm room
        23.68
        """
        x0, y0, x1, y1 = self.scenario.room
        p = self.scenario.pusher
        return math.hypot(x1 - x0, y1 - y0) + 0.5 * math.hypot(p.depth, p.width) + 1.0

    def simulate_push(
        self, state: WorldState, push: Push, region: BaseGeometry | None = None
    ) -> PushOutcome:
        """Simulate the linear push ``push`` from ``state`` (paper Sec. III, IV-B, V).

        ``region`` is the region to clear (the footprint, or for Level 2 the region the
        Level-1 object would sweep); without it, the push runs to the distance cap
        (``push.max_distance`` or the settings' ``max_distance``) or until rule (1).

        The pusher is placed and backed off as the paper's Sec. V says (**infeasible** if
        it then overlaps another object or leaves the room), driven along φ until
        termination rule (1) (**blocked**), (2) (**cleared**) or (3) (**capped**), then
        withdrawn while every body comes to rest. An object that does not overlap
        ``region`` at all is ``cleared`` at once, with no simulation.

        With no cap (``push.max_distance`` is ``math.inf``, or it is None and the
        settings' ``max_distance`` is None) there is no rule (3): the push runs until
        rule (1) or (2), or — with no region — until rule (1); only the
        :attr:`safety_limit` (the pusher has left the room) ends it ``capped``.

        Under the contact rule ``"stop"`` (design §1.1; Sec. IV-B, "we detect any object
        O_j that blocks the motion of o13") the push is also **blocked** when ``O_j`` first
        touches another object, which is then the blocking object. The pusher stops
        driving at that step; the contact is not solved in it, and ``O_j`` is moved back
        out of the overlap that step made and comes to rest there, just touching the
        blocking object: the blocking object stops its motion, so ``O_j`` does not slide on
        into it (the paper's slow push, where an object moves only while it is pushed);
        then every body settles as after any stop, and the reported distance is the
        pusher's travel up to the contact.

        Contact at the start of the push: an object ``O_j`` already touches (a settled
        contact, resting against it) stops the push only once ``O_j`` is pushed into it —
        φ points into the contact (it stops at the first step), or ``O_j``, turning, sets
        that object moving; a push along it or away from it goes on — as rule (1) treats
        an object resting against a wall. The other object is left where it was. Contacts
        of the pusher itself and between other objects never stop a push (though a
        resting object that the pusher sets moving counts as set moving).

        Parameters
        ----------
        state
            The state to push from; it is restored into the space first.
        push
            The object, the direction φ (rad) and an optional distance cap (cm; None: the
            settings' ``max_distance``; ``math.inf``: no cap).
        region
            The region to clear, or None.

        Returns
        -------
        PushOutcome
            Status, distance travelled, settled state, blocking object, objects moved and
            animation frames.

        Raises
        ------
        PushError
            If the push names no object of the scenario, its angle is not finite, or its
            distance cap is not positive. A fixed object is not an error: its push is
            ``infeasible``.
        """
        j, cap = self._checked(push)
        self.steps_taken = 0
        if not self._movable[j]:
            return PushOutcome(push, "infeasible", 0.0, state, None, ())
        polys, resting = self._geometry(state)
        if region is not None and not _overlaps(polys[j], region):
            return PushOutcome(push, "cleared", 0.0, state, None, ())  # Sec. IV-B (2) holds already
        start = self._place(state, j, push.angle, polys)
        if start is None:
            return PushOutcome(push, "infeasible", 0.0, state, None, ())
        self._load(state, j, region, resting, start)
        status, distance, frames = self._drive(start, cap, region)
        self._settle()
        return self._read(state, push, status, distance, frames)

    def _checked(self, push: Push) -> tuple[int, float | None]:
        """The pushed object's index and the push's cap (None: no rule (3)); PushError if wrong."""
        sc = self.scenario
        try:
            j = sc.index(push.object)
        except KeyError:
            raise PushError("push", "object", f"no object named {push.object!r} in {sc.name!r}") from None
        cap = self.settings.max_distance if push.max_distance is None else push.max_distance
        if cap is not None and not cap > 0:  # NaN too
            raise PushError("push", "distance", f"must be positive (math.inf: no cap), got {cap!r}")
        if cap == math.inf:
            cap = None  # no rule (3): design §1.1, reading "push cap = none"
        if not math.isfinite(push.angle):
            raise PushError("push", "angle", f"must be finite, got {push.angle!r}")
        return j, cap

    # Phase 1, place: where the pusher starts.
    def _place(self, state: WorldState, j: int, phi: float, polys: Sequence[Sequence[Point]]) -> Pose | None:
        """The pusher's start behind ``O_j`` for a push along φ, or None if it is infeasible."""
        sc = self.scenario
        # Sec. V: place O_g at the centre of mass of O_j oriented φ, back off along φ − π
        # until it no longer overlaps O_j.
        com = state.poses[j]
        pusher_len, pusher_wid = sc.pusher.depth, sc.pusher.width
        back = backoff_distance(polys[j], (com.x, com.y), phi, pusher_len, pusher_wid)
        back += self.settings.backoff_gap
        ux, uy = math.cos(phi), math.sin(phi)
        start = Pose(com.x - ux * back, com.y - uy * back, phi)
        pusher_poly = rectangle(start, pusher_len, pusher_wid)
        x0, y0, x1, y1 = sc.room
        reach = 0.5 * math.hypot(pusher_len, pusher_wid)
        if not all(x0 <= x <= x1 and y0 <= y <= y1 for x, y in pusher_poly) or any(
            k != j
            and math.hypot(p.x - start.x, p.y - start.y) < reach + self._radius[k]
            and polygons_overlap(pusher_poly, polys[k])
            for k, p in enumerate(state.poses)
        ):
            return None  # it then overlaps another object or leaves the room: infeasible
        return start

    def _load(self, state: WorldState, j: int, region: BaseGeometry | None,
              resting: Sequence[bool], start: Pose) -> None:
        """Put the push into the space: ``state``, the region's sensors, the pusher at ``start``."""
        self.restore(state)
        self._set_region(region)
        self._prepare_types(j, resting)
        self._arm({j}, start.theta)
        ux, uy = self._push_dir
        speed = self.settings.speed  # Sec. III: the constant velocity ε
        pusher = self._pusher
        pusher.angle = start.theta
        pusher.position = (start.x, start.y)
        pusher.velocity = (ux * speed, uy * speed)

    # Phase 2, drive: the termination rules.
    def _drive(self, start: Pose, cap: float | None,
               region: BaseGeometry | None) -> tuple[PushStatus, float, list[Frame]]:
        """Drive the pusher along φ until a termination rule ends the push.

        Returns the status, the pusher's travel (cm) and the animation frames so far;
        :attr:`steps_taken` is the number of steps driven.
        """
        s, step = self.settings, self._cp.step
        ux, uy = self._push_dir
        step_len = s.speed * s.dt
        limit = self.safety_limit if cap is None else cap
        # Termination (3), ours (design §1.1): the distance cap, or the safety limit.
        n_max = max(1, math.ceil(limit / step_len - 1e-9))
        frames: list[Frame] = [self._frame(0.0, start)]
        status: PushStatus = "capped"
        n = 0
        cspace, dt = self._cspace, s.dt
        self._driving = self._opening = True
        while n < n_max:
            step(cspace, dt)  # Space.step without pymunk's add/remove queue
            n += 1
            self._opening = False
            if self._hit_wall:
                status = "blocked"  # Sec. IV-B: termination (1), a wall or an unpushable object
                break
            if self._stop_rule and self._resting and self._contact_stop is None:
                self._resting_moved()
            if self._contact_stop is not None:
                status = "blocked"  # contact rule "stop" (design §1.1; Sec. IV-B): O_j touched an object
                break
            if region is not None and self._region_contacts <= 0:
                status = "cleared"  # Sec. IV-B: termination (2), O_j ∩ footprint = ∅
                break
            if n % s.frame_every == 0:
                d = n * step_len
                frames.append(self._frame(n * s.dt, Pose(start.x + ux * d, start.y + uy * d, start.theta)))
        self._driving = False
        self.steps_taken = n
        distance = self._travel(min(limit, n * step_len))
        if frames[-1].t != n * s.dt:  # a capped push may have just recorded this step
            end = Pose(start.x + ux * distance, start.y + uy * distance, start.theta)
            frames.append(self._frame(n * s.dt, end))
        return status, distance, frames

    def _travel(self, driven: float) -> float:
        """The pusher's travel (cm) after driving ``driven``; "stop": ``O_j`` left at the contact.

        Contact rule "stop" (design §1.1): ``O_j`` comes to rest just touching the blocking
        object — out of the overlap the last step made, not sliding on into it — and the
        travel is the pusher's when it touched.
        """
        if self._contact_stop is None:
            return driven
        cp, body = self._cp, self._body_refs[self._pushed]
        px, py, _ = cp.pose(body)
        for nx, ny, depth in self._unstick:
            px, py = px - nx * depth, py - ny * depth
        cp.halt(body)
        cp.move_to(body, px, py)
        if self._pressed is not None:  # drop what the pressed contact gave the other object
            cp.halt(self._body_refs[self._pressed])
        if not self._unstick:
            return driven
        ux, uy = self._push_dir
        return max(0.0, driven - sum(depth * max(0.0, nx * ux + ny * uy) for nx, ny, depth in self._unstick))

    # Phase 3, settle: the paper's condition 3.
    def _settle(self) -> None:
        """Withdraw the pusher and step until every touched body is at rest (Sec. III, condition 3)."""
        s, step, cspace = self.settings, self._cp.step, self._cspace
        self._pusher.velocity = (0.0, 0.0)
        self._pusher.position = self._park
        settled = 0
        touched_bodies = [self._bodies[i] for i in sorted(self._touched)]
        while settled < s.settle_steps:
            step(cspace, s.dt)
            settled += 1
            if settled >= self._persistence and all(
                b is None or (b.velocity.length < s.still_speed
                              and abs(b.angular_velocity) < s.still_speed)
                for b in touched_bodies
            ) and self._max_penetration(touched_bodies) <= s.max_penetration:
                break
        self.steps_taken += settled

    # Phase 4, read: the outcome.
    def _read(self, state: WorldState, push: Push, status: PushStatus, distance: float,
              frames: list[Frame]) -> PushOutcome:
        """The push's outcome: the settled state, the objects moved, the blocking object."""
        s, sc, pose_of = self.settings, self.scenario, self._cp.pose
        poses = self._poses
        moved = []
        touched = sorted(self._touched)
        tol = s.moved_tolerance
        for i in touched:
            b = self._body_refs[i]
            if b is None:
                continue
            new, old = Pose(*pose_of(b)), state.poses[i]
            if abs(new.x - old.x) > tol or abs(new.y - old.y) > tol or abs(new.theta - old.theta) > tol:
                moved.append(sc.obstacles[i].name)
            poses[i] = new
        self._clean_up(touched)
        result = WorldState(tuple(poses))
        self._base = result
        self._last = (state, touched)
        frames.append(self._frame(self.steps_taken * s.dt, None))
        # Sec. IV-B: "the first blocking object O_j" is returned to the planner.
        blocking: str | None = None
        if self._contact_stop is not None:
            blocking = sc.obstacles[self._contact_stop].name
        elif self._first_blocker is not None:
            blocking = sc.obstacles[self._first_blocker].name
        elif status == "blocked":
            blocking = "wall"
        return PushOutcome(push, status, distance, result, blocking, tuple(moved), tuple(frames))

    def _max_penetration(self, bodies: Sequence[pymunk.Body | None]) -> float:
        deepest = [0.0]
        depth = self._cp.depth

        def visit(arbiter: pymunk.Arbiter) -> None:
            deepest[0] = max(deepest[0], depth(arbiter))

        for body in bodies:
            if body is not None:
                body.each_arbiter(visit)
        return deepest[0]

    def _frame(self, t: float, pusher: Pose | None) -> Frame:
        pose_of, names, refs = self._cp.pose, self._names, self._body_refs
        out = tuple((names[i], Pose(*pose_of(refs[i]))) for i in sorted(self._touched) if refs[i] is not None)
        return Frame(t, pusher, out)

    def _geometry(self, state: WorldState) -> tuple[list[tuple[Point, ...]], list[bool]]:
        """Object polygons at ``state`` and which objects rest against a wall (cached)."""
        if state is self._geo_state:
            return self._geo
        sc = self.scenario
        polys = sc.polygons(state)
        x0, y0, x1, y1 = sc.room
        fixed = [k for k, m in enumerate(self._movable) if not m]
        resting = [
            any(x - x0 < _REST_DIST or x1 - x < _REST_DIST or y - y0 < _REST_DIST
                or y1 - y < _REST_DIST for x, y in poly)
            or any(_near(poly, polys[k]) for k in fixed if k != i)
            for i, poly in enumerate(polys)
        ]
        self._geo_state, self._geo = state, (polys, resting)
        return self._geo

    def _prepare_types(self, j: int, resting: Sequence[bool]) -> None:
        """Collision types for this push: the pushed object, and objects resting on walls.

        An object already touching a wall counts as colliding with it (rule 1) only once
        the contact carries force, so a push never stops on a contact it did not make.
        """
        for i, movable in enumerate(self._movable):
            if not movable:
                continue
            want = _TYPE_FOR[(i == j, resting[i])]
            if self._types[i] != want:
                ref = self._shape_refs[i]
                self._cp.set_collision_type(ref, want)
                self._cp.set_filter(ref, self._target if i == j else self._solid)
                self._types[i] = want
        self._pushed = j


def _near(a: Sequence[Point], b: Sequence[Point]) -> bool:
    return bool(shapely.Polygon(a).distance(shapely.Polygon(b)) < _REST_DIST)


def _overlaps(vertices: Sequence[Point], region: BaseGeometry) -> bool:
    poly = shapely.Polygon(vertices)
    return bool(region.intersects(poly) and region.intersection(poly).area > AREA_EPS)


@functools.lru_cache(maxsize=256)
def _mean_radius(local: tuple[Point, ...], n: int = 60) -> float:
    """Mean distance of the polygon's area from its centroid, ∫r dA / A, on a fixed grid.

    Times μ·m·g it is the floor's friction torque on a sliding, spinning object.
    """
    xs = [p[0] for p in local]
    ys = [p[1] for p in local]
    gx, gy = np.meshgrid(np.linspace(min(xs), max(xs), n + 1)[:-1] + (max(xs) - min(xs)) / (2 * n),
                         np.linspace(min(ys), max(ys), n + 1)[:-1] + (max(ys) - min(ys)) / (2 * n))
    inside = shapely.contains_xy(shapely.Polygon(local), gx, gy)
    return float(np.hypot(gx[inside], gy[inside]).mean()) if inside.any() else 0.0


def backoff_distance(
    vertices: Sequence[Point], com: Point, angle: float, depth: float, width: float
) -> float:
    """How far the pusher must back off along ``angle − π`` to clear the polygon (paper Sec. V).

    The pusher ``O_g``, centred at ``com`` and oriented ``angle``, moves along
    ``angle − π`` until it stops overlapping the convex polygon.

    Exact, by the separating-axis theorem: along each axis the overlap holds for an
    interval of back-off distances; the pusher is clear once one axis separates.

    Parameters
    ----------
    vertices
        The pushed object's convex polygon ``O_j`` (cm).
    com
        Its centre of mass (cm), where the pusher starts.
    angle
        The push direction φ (rad).
    depth
        The pusher's side along φ (cm).
    width
        The pusher's side across φ (cm).

    Returns
    -------
    float
        The back-off distance (cm), ≥ 0.

    Examples
    --------
    >>> square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
    >>> backoff_distance(square, (0.0, 0.0), 0.0, 1.0, 4.0)  # 1 cm to the edge + half the depth
    1.5
    """
    ux, uy = math.cos(angle), math.sin(angle)
    cx, cy = com
    hd, hw = 0.5 * depth, 0.5 * width
    axes = [(ux, uy), (-uy, ux)]
    n = len(vertices)
    for i in range(n):
        (xa, ya), (xb, yb) = vertices[i], vertices[(i + 1) % n]
        nx, ny = yb - ya, xa - xb
        norm = math.hypot(nx, ny)
        axes.append((nx / norm, ny / norm))
    best = math.inf
    for nx, ny in axes:
        k = ux * nx + uy * ny
        if abs(k) < 1e-12:
            continue
        # The pusher's projection: centre ± half extents along its two axes.
        c = cx * nx + cy * ny
        e = hd * abs(k) + hw * abs(-uy * nx + ux * ny)
        pb = [x * nx + y * ny for x, y in vertices]
        # Moving back by t shifts the pusher's interval by -t·k.
        t1 = (c + e - min(pb)) / k
        t2 = (c - e - max(pb)) / k
        best = min(best, max(t1, t2))
    return max(0.0, best)


def convex_pieces(region: BaseGeometry) -> list[list[Point]]:
    """Split a region into convex polygons (itself if convex, else triangles).

    pymunk shapes are convex; the region to clear becomes one sensor shape per piece.

    Parameters
    ----------
    region
        A shapely polygon or multipolygon (a footprint or a Level-2 sweep).

    Returns
    -------
    list of list of (float, float)
        The pieces' corners (cm); empty parts are dropped.

    Examples
    --------
    >>> len(convex_pieces(shapely.box(0, 0, 2, 1)))
    1
    >>> ell = shapely.Polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
    >>> pieces = convex_pieces(ell)  # not convex: triangles
    >>> {len(p) for p in pieces}, sum(shapely.Polygon(p).area for p in pieces)
    ({3}, 3.0)
    """
    geoms = getattr(region, "geoms", [region])
    pieces: list[list[Point]] = []
    for g in geoms:
        if g.is_empty or g.area <= 0:
            continue
        if abs(g.convex_hull.area - g.area) <= 1e-9 * max(1.0, g.area):
            pieces.append([(float(x), float(y)) for x, y in list(g.convex_hull.exterior.coords)[:-1]])
            continue
        tris = shapely.constrained_delaunay_triangles(g)
        for t in tris.geoms:
            if t.area > 1e-12:
                pieces.append([(float(x), float(y)) for x, y in list(t.exterior.coords)[:-1]])
    return pieces


__all__ = ["PhysicsSettings", "World", "backoff_distance", "convex_pieces", "place_points"]
