"""The Chipmunk shim: the one place that reaches under pymunk's public API.

:class:`~namo_edu.physics.World` needs a few things done fast between and during pushes:
stepping the space, reading and setting body poses, clearing the solver's hidden state
(bias velocities, cached contacts, the friction joints' accumulated impulses) so that a
push depends on its inputs only (design §1). Two backends do them, with the same methods:

* :class:`ChipmunkBackend` calls Chipmunk's C functions through pymunk's bindings
  (``pymunk._chipmunk``: ``ffi``, ``lib``) — the fast one, the default;
* :class:`PymunkBackend` uses pymunk's public API only (``Body.position``,
  ``Body.update_position``, ``Space.step``, a new joint object where the C backend
  re-initialises the old one, ...).

Both leave a space in the same state, bit for bit, so a push gives the same outcome through
either (``tests/test_chipmunk_shim.py``). The C backend is used unless ``pymunk._chipmunk``
cannot be imported or lacks a function, a type or a field the shim needs (a pymunk whose
binary interface differs), or the environment variable ``NAMO_EDU_PURE_PYMUNK`` is ``1``
when this module is first imported; :func:`use_pure_pymunk` switches for worlds built
afterwards. No other module of the package imports ``pymunk._chipmunk``.

Handles: a backend works on *references* to pymunk objects (:meth:`~Backend.space_ref`,
:meth:`~Backend.body_ref`, :meth:`~Backend.shape_ref`) — C pointers for the C backend, the
pymunk objects themselves for the public one — so the inner loop pays no attribute lookups.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import pymunk

#: The Chipmunk functions the C backend calls.
_FUNCTIONS = (
    "cpSpaceStep", "cpSpaceSetCurrentTimeStep", "cpSpaceSetIterations",
    "cpSpaceSetCollisionPersistence", "cpSpaceAddConstraint", "cpSpaceRemoveConstraint",
    "cpBodyGetPosition", "cpBodyGetAngle", "cpBodySetPosition", "cpBodySetAngle",
    "cpBodySetVelocity", "cpBodySetAngularVelocity", "cpBodyUpdatePosition",
    "cpShapeSetFilter", "cpShapeSetCollisionType", "cpArbiterGetCount", "cpArbiterGetDepth",
    "cpPivotJointInit", "cpGearJointInit", "cpConstraintSetMaxForce", "cpConstraintSetMaxBias",
)
#: The C types it builds or casts to.
_TYPES = ("cpVect *", "cpShapeFilter *", "cpPivotJoint *", "cpGearJoint *")


class Backend:
    """What :class:`~namo_edu.physics.World` needs done to a pymunk space (the interface).

    Every method takes references made by :meth:`space_ref`, :meth:`body_ref` and
    :meth:`shape_ref` of the same backend.
    """

    #: ``"chipmunk"`` or ``"pymunk"``.
    name = "interface"

    def new_space(self, dt: float) -> pymunk.Space:
        """An empty space whose last time step is ``dt``, as if it had been stepped once.

        Chipmunk scales the impulses it carries over from one step to the next by the ratio
        of the time steps; with the last step ``dt`` already, the first push of a world is
        solved as every later one.

        Parameters
        ----------
        dt
            The time step (s) the world will use.

        Returns
        -------
        pymunk.Space
            The new, empty space.
        """
        raise NotImplementedError

    def space_ref(self, space: pymunk.Space) -> Any:
        """The reference to ``space`` the other methods take.

        Parameters
        ----------
        space
            A pymunk space.

        Returns
        -------
        Any
            Its reference.
        """
        raise NotImplementedError

    def body_ref(self, body: pymunk.Body) -> Any:
        """The reference to ``body`` the other methods take.

        Parameters
        ----------
        body
            A pymunk body.

        Returns
        -------
        Any
            Its reference.
        """
        raise NotImplementedError

    def shape_ref(self, shape: pymunk.Shape) -> Any:
        """The reference to ``shape`` the other methods take.

        Parameters
        ----------
        shape
            A pymunk shape.

        Returns
        -------
        Any
            Its reference.
        """
        raise NotImplementedError

    def shape_filter(self, categories: int, mask: int) -> Any:
        """A collision filter (group 0) in the form :meth:`set_filter` takes.

        Parameters
        ----------
        categories, mask
            The filter's category and mask bits.

        Returns
        -------
        Any
            The filter.
        """
        raise NotImplementedError

    def step(self, space: Any, dt: float) -> None:
        """Step the space by ``dt`` (pymunk's add/remove queue is not run).

        Parameters
        ----------
        space
            The space's reference.
        dt
            The time step (s).
        """
        raise NotImplementedError

    def flush_step(self, space: Any, dt: float, iterations: int, persistence: int) -> None:
        """One step that forgets every cached contact not touched in it, solved once.

        Collision persistence 1 and one solver iteration for that step; then ``iterations``
        and ``persistence`` are set back.

        Parameters
        ----------
        space
            The space's reference.
        dt
            The time step (s).
        iterations
            The solver iterations to set back.
        persistence
            The collision persistence (steps) to set back.
        """
        raise NotImplementedError

    def set_filter(self, shape: Any, shape_filter: Any) -> None:
        """Give the shape a collision filter made by :meth:`shape_filter`.

        Parameters
        ----------
        shape
            The shape's reference.
        shape_filter
            The filter.
        """
        raise NotImplementedError

    def set_collision_type(self, shape: Any, collision_type: int) -> None:
        """Give the shape a collision type.

        Parameters
        ----------
        shape
            The shape's reference.
        collision_type
            The collision type.
        """
        raise NotImplementedError

    def pose(self, body: Any) -> tuple[float, float, float]:
        """The body's position and angle.

        Parameters
        ----------
        body
            The body's reference.

        Returns
        -------
        tuple of float
            ``(x, y, angle)`` (cm, rad).
        """
        raise NotImplementedError

    def place(self, body: Any, x: float, y: float, angle: float) -> None:
        """Put the body at rest at a pose: velocities zeroed, then the angle and position set.

        Parameters
        ----------
        body
            The body's reference.
        x, y
            Its position (cm).
        angle
            Its angle (rad).
        """
        raise NotImplementedError

    def move_to(self, body: Any, x: float, y: float) -> None:
        """Set the body's position only.

        Parameters
        ----------
        body
            The body's reference.
        x, y
            Its position (cm).
        """
        raise NotImplementedError

    def halt(self, body: Any) -> None:
        """Stop the body: bias velocities cleared (a position update of 0 s), velocities zeroed.

        Parameters
        ----------
        body
            The body's reference.
        """
        raise NotImplementedError

    def joints_ref(self, space: pymunk.Space, joints: Sequence[pymunk.Constraint]) -> Any:
        """A reference to pivot and gear joints (in the space) that :meth:`renew_joints` takes.

        Parameters
        ----------
        space
            The space the joints are in.
        joints
            :class:`pymunk.PivotJoint` and :class:`pymunk.GearJoint` objects.

        Returns
        -------
        Any
            The reference.
        """
        raise NotImplementedError

    def renew_joints(self, space: Any, joints: Any) -> None:
        """Make the joints as new (no accumulated impulse), one after the other.

        Each joint is taken out of the space, made as it was made first (bodies, anchors or
        phase and ratio, its maximal force; maximal bias 0) and put back, so the space's
        list of constraints ends in the same order under either backend.

        Parameters
        ----------
        space
            The space's reference.
        joints
            The joints' reference from :meth:`joints_ref`.
        """
        raise NotImplementedError

    def depth(self, arbiter: pymunk.Arbiter) -> float:
        """The deepest penetration (cm, > 0 for an overlap) among an arbiter's contacts.

        Parameters
        ----------
        arbiter
            A pymunk arbiter.

        Returns
        -------
        float
            The largest ``-distance`` of its contact points, 0 with none.
        """
        raise NotImplementedError


class PymunkBackend(Backend):
    """The backend on pymunk's public API only; slower, and equal to :class:`ChipmunkBackend`."""

    name = "pymunk"

    def new_space(self, dt: float) -> pymunk.Space:
        space = pymunk.Space()
        space.step(dt)  # nothing in it: only its last time step becomes dt
        return space

    def space_ref(self, space: pymunk.Space) -> Any:
        return space

    def body_ref(self, body: pymunk.Body) -> Any:
        return body

    def shape_ref(self, shape: pymunk.Shape) -> Any:
        return shape

    def shape_filter(self, categories: int, mask: int) -> Any:
        return pymunk.ShapeFilter(group=0, categories=categories, mask=mask)

    def step(self, space: Any, dt: float) -> None:
        space.step(dt)

    def flush_step(self, space: Any, dt: float, iterations: int, persistence: int) -> None:
        space.collision_persistence = 1
        space.iterations = 1
        space.step(dt)
        space.iterations = iterations
        space.collision_persistence = persistence

    def set_filter(self, shape: Any, shape_filter: Any) -> None:
        shape.filter = shape_filter

    def set_collision_type(self, shape: Any, collision_type: int) -> None:
        shape.collision_type = collision_type

    def pose(self, body: Any) -> tuple[float, float, float]:
        p = body.position
        return p.x, p.y, body.angle

    def place(self, body: Any, x: float, y: float, angle: float) -> None:
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0
        body.angle = angle
        body.position = (x, y)

    def move_to(self, body: Any, x: float, y: float) -> None:
        body.position = (x, y)

    def halt(self, body: Any) -> None:
        pymunk.Body.update_position(body, 0.0)
        body.velocity = (0.0, 0.0)
        body.angular_velocity = 0.0

    def joints_ref(self, space: pymunk.Space, joints: Sequence[pymunk.Constraint]) -> Any:
        return list(joints)

    def renew_joints(self, space: Any, joints: Any) -> None:
        for k, old in enumerate(joints):
            space.remove(old)
            if isinstance(old, pymunk.PivotJoint):
                new: pymunk.Constraint = pymunk.PivotJoint(old.a, old.b, old.anchor_a, old.anchor_b)
            else:
                new = pymunk.GearJoint(old.a, old.b, old.phase, old.ratio)
            new.max_force = old.max_force
            new.max_bias = 0.0
            space.add(new)
            joints[k] = new

    def depth(self, arbiter: pymunk.Arbiter) -> float:
        return max((-p.distance for p in arbiter.contact_point_set.points), default=0.0)


class ChipmunkBackend(Backend):
    """The backend on Chipmunk's C functions (``pymunk._chipmunk``); the fast default.

    Parameters
    ----------
    ffi, lib
        ``pymunk._chipmunk.ffi`` and ``pymunk._chipmunk.lib``.
    """

    name = "chipmunk"

    def __init__(self, ffi: Any, lib: Any) -> None:
        self._ffi, self._lib = ffi, lib
        self._zero = ffi.new("cpVect *", (0.0, 0.0))[0]
        # Bound once: these are the inner loop's calls.
        self.step = lib.cpSpaceStep  # type: ignore[method-assign]
        self.set_filter = lib.cpShapeSetFilter  # type: ignore[method-assign]

    def new_space(self, dt: float) -> pymunk.Space:
        space = pymunk.Space()
        self._lib.cpSpaceSetCurrentTimeStep(space._space, dt)
        return space

    def space_ref(self, space: pymunk.Space) -> Any:
        return space._space

    def body_ref(self, body: pymunk.Body) -> Any:
        return body._body

    def shape_ref(self, shape: pymunk.Shape) -> Any:
        return shape._shape

    def shape_filter(self, categories: int, mask: int) -> Any:
        return self._ffi.new("cpShapeFilter *", (0, categories, mask))[0]

    def flush_step(self, space: Any, dt: float, iterations: int, persistence: int) -> None:
        lib = self._lib
        lib.cpSpaceSetCollisionPersistence(space, 1)
        lib.cpSpaceSetIterations(space, 1)
        lib.cpSpaceStep(space, dt)
        lib.cpSpaceSetIterations(space, iterations)
        lib.cpSpaceSetCollisionPersistence(space, persistence)

    def set_collision_type(self, shape: Any, collision_type: int) -> None:
        self._lib.cpShapeSetCollisionType(shape, collision_type)

    def pose(self, body: Any) -> tuple[float, float, float]:
        p = self._lib.cpBodyGetPosition(body)
        return p.x, p.y, self._lib.cpBodyGetAngle(body)

    def place(self, body: Any, x: float, y: float, angle: float) -> None:
        lib = self._lib
        lib.cpBodySetVelocity(body, self._zero)
        lib.cpBodySetAngularVelocity(body, 0.0)
        lib.cpBodySetAngle(body, angle)
        lib.cpBodySetPosition(body, (x, y))

    def move_to(self, body: Any, x: float, y: float) -> None:
        self._lib.cpBodySetPosition(body, (x, y))

    def halt(self, body: Any) -> None:
        lib = self._lib
        lib.cpBodyUpdatePosition(body, 0.0)  # clears the bias velocities
        lib.cpBodySetVelocity(body, self._zero)
        lib.cpBodySetAngularVelocity(body, 0.0)

    def joints_ref(self, space: pymunk.Space, joints: Sequence[pymunk.Constraint]) -> Any:
        # (constraint, initialiser, its arguments, max force) for each joint
        ffi, lib = self._ffi, self._lib
        out: list[tuple[Any, Any, tuple[Any, ...], float]] = []
        for j in joints:
            a, b = j.a._body, j.b._body
            if isinstance(j, pymunk.PivotJoint):
                anchors = [ffi.new("cpVect *", tuple(v))[0] for v in (j.anchor_a, j.anchor_b)]
                args: tuple[Any, ...] = (ffi.cast("cpPivotJoint *", j._constraint), a, b, *anchors)
                out.append((j._constraint, lib.cpPivotJointInit, args, j.max_force))
            else:
                args = (ffi.cast("cpGearJoint *", j._constraint), a, b, j.phase, j.ratio)
                out.append((j._constraint, lib.cpGearJointInit, args, j.max_force))
        return out

    def renew_joints(self, space: Any, joints: Any) -> None:
        lib = self._lib
        for c, init, args, force in joints:
            lib.cpSpaceRemoveConstraint(space, c)
            init(*args)  # a fresh joint: no accumulated impulse
            lib.cpConstraintSetMaxForce(c, force)
            lib.cpConstraintSetMaxBias(c, 0.0)
            lib.cpSpaceAddConstraint(space, c)

    def depth(self, arbiter: pymunk.Arbiter) -> float:
        lib, a = self._lib, arbiter._arbiter
        return max((-lib.cpArbiterGetDepth(a, k) for k in range(lib.cpArbiterGetCount(a))), default=0.0)


def _chipmunk_backend() -> ChipmunkBackend | None:
    """The C backend, or None if ``pymunk._chipmunk`` is missing or not the interface it expects."""
    try:
        from pymunk._chipmunk import ffi, lib
    except ImportError:
        return None
    try:
        if not all(hasattr(lib, f) for f in _FUNCTIONS):
            return None
        for t in _TYPES:
            ffi.typeof(t)
        cp = ChipmunkBackend(ffi, lib)
        return cp if _agrees(cp) else None
    except Exception:  # any failure of the binary interface: fall back to the public API
        return None


def _agrees(cp: Backend) -> bool:
    """Whether ``cp`` does what pymunk's public API says it did, on a one-body space."""
    space = cp.new_space(0.125)
    body = pymunk.Body(2.0, 3.0)
    shape = pymunk.Poly.create_box(body, (1.0, 2.0))
    pivot = pymunk.PivotJoint(space.static_body, body, (0.0, 0.0), (0.5, 0.0))
    gear = pymunk.GearJoint(space.static_body, body, 0.25, 1.0)
    pivot.max_force, gear.max_force = 7.0, 11.0
    space.add(body, shape, pivot, gear)
    ref = cp.body_ref(body)
    cp.place(ref, 1.5, -2.0, 0.25)
    cp.set_filter(cp.shape_ref(shape), cp.shape_filter(2, 5))
    cp.set_collision_type(cp.shape_ref(shape), 3)
    cp.renew_joints(cp.space_ref(space), cp.joints_ref(space, (pivot, gear)))
    cp.step(cp.space_ref(space), 0.125)
    renewed: list[Any] = sorted(space.constraints, key=lambda c: isinstance(c, pymunk.GearJoint))
    pivot, gear = renewed
    return (space.current_time_step == 0.125 and cp.pose(ref) == (*body.position, body.angle)
            and shape.filter == pymunk.ShapeFilter(0, 2, 5) and shape.collision_type == 3
            and (pivot.max_force, pivot.max_bias, gear.max_force, gear.max_bias) == (7.0, 0.0, 11.0, 0.0)
            and tuple(pivot.anchor_b) == (0.5, 0.0) and gear.phase == 0.25)


PURE = PymunkBackend()
"""The backend on pymunk's public API."""
CHIPMUNK = _chipmunk_backend()
"""The backend on Chipmunk's C functions, or None where ``pymunk._chipmunk`` is unusable."""
#: The backend chosen, in a one-item list (chosen again by :func:`use_pure_pymunk`).
_ACTIVE: list[Backend] = [PURE if CHIPMUNK is None or os.environ.get("NAMO_EDU_PURE_PYMUNK") == "1"
                          else CHIPMUNK]


def backend() -> Backend:
    """The backend that worlds built now use.

    Returns
    -------
    Backend
        :data:`CHIPMUNK`, or :data:`PURE` if it is unusable, or chosen by
        ``NAMO_EDU_PURE_PYMUNK=1`` or :func:`use_pure_pymunk`.
    """
    return _ACTIVE[0]


def use_pure_pymunk(pure: bool = True) -> Backend:
    """Choose the backend of the worlds built from now on (worlds built before keep theirs).

    Parameters
    ----------
    pure
        True: pymunk's public API only; False: Chipmunk's C functions, if usable.

    Returns
    -------
    Backend
        The backend now chosen (:data:`PURE` if ``pure`` is False but the C one is unusable).

    Examples
    --------
    >>> was = backend()
    >>> use_pure_pymunk().name
    'pymunk'
    >>> _ = use_pure_pymunk(was is PURE)
    """
    _ACTIVE[0] = PURE if pure or CHIPMUNK is None else CHIPMUNK
    return _ACTIVE[0]
