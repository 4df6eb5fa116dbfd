"""The world's observation: a fixed-size float32 vector (the paper's o, eq. (3)), layout below.

Each item: index, fields, then their units / meaning.

* 0-6: ego x, y, theta, v, psi, a_prev, rho_prev. Rear axle [m], heading clockwise from north [rad],
  [m/s], [rad], [m/s^2], [rad/s].
* 7-9: has_entered_stop_region, has_stopped_in_stop_region, waited. 0/1, 0/1, [s] (-dt when not
  waiting).
* 10-15: s, lane offset, heading error, lane index, to junction exit, to goal. Front bumper past the
  stop line [m], from the lane centre [m], [rad], 0/1, [m], [m].
* 16-35: the 20 atoms in `predicates.ATOMS` order. 0/1 (the paper's y).
* 36 + 8j ...: vehicle j = 0..5, nearest first: present, dx, dy, v, a_prev, waited, crossing, s.
  0/1, X - X_j [m], Y - Y_j [m] (front bumpers), [m/s], [m/s^2], [s], 1 if on the other route,
  its s [m].

Absent vehicles (fewer than 6) are all zeros, `present` included.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.intersection import RouteFrame
from wisemove_sumo.world.predicates import ATOMS
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView

MAX_VEHICLES = 6
"""Other vehicles in the observation (the paper's N), nearest first, zero-padded."""
VEHICLE_FIELDS = ("present", "dx", "dy", "v", "a_prev", "waited", "crossing", "s")
FIELDS: tuple[str, ...] = (
    *("x", "y", "theta", "v", "psi", "a_prev", "rho_prev"),
    *("has_entered_stop_region", "has_stopped_in_stop_region", "waited"),
    *("s", "lane_offset", "heading_error", "lane", "to_junction_exit", "to_goal"),
    *(f"atom:{a}" for a in ATOMS),
    *(f"veh{j}:{f}" for j in range(MAX_VEHICLES) for f in VEHICLE_FIELDS),
)
"""Name of each observation entry, in order."""
SIZE = len(FIELDS)


def heading_error(heading: float, route: RouteFrame, s: float | None = None) -> float:
    """Signed heading minus the route's heading at s (None: at its stop line), wrapped to [-pi, pi) [rad]."""
    reference = route.heading if s is None else route.heading_at(s)
    return (heading - reference + math.pi) % (2 * math.pi) - math.pi


def nearest_first(view: VehicleView, others: Sequence[VehicleView], limit: int | None = None) -> list[int]:
    """Indices into `others`, nearest to `view` first (front bumper to front bumper), at most `limit` of them.

    A stable sort on the squared distance: vehicles at the same distance keep their order in `others`.
    The distances are computed in one comprehension, not by a key function per vehicle (about half
    the time at 24 NPCs; the same floats, so the same order).
    """
    x, y = view.x, view.y
    distances = [(o.x - x) ** 2 + (o.y - y) ** 2 for o in others]
    order = sorted(range(len(distances)), key=distances.__getitem__)
    return order if limit is None else order[:limit]


class ObservationInputs(NamedTuple):
    """Everything `observe` reads, kept by the world so the vector is only built when asked for."""

    ego: BicycleState
    view: VehicleView
    state: DiscreteState
    """The ego's discrete state."""
    atoms: dict[str, bool]
    others: Sequence[VehicleView]
    other_states: Sequence[DiscreteState]
    """Aligned with `others`."""
    dt: float


def observe(
    ego: BicycleState,
    view: VehicleView,
    state: DiscreteState,
    atoms: dict[str, bool],
    others: Sequence[VehicleView],
    other_states: Sequence[DiscreteState],
    dt: float,
) -> np.ndarray:
    """Builds the observation vector of the layout above (`observe(*inputs)` for `ObservationInputs`)."""
    route = view.route
    values = [
        ego.x,
        ego.y,
        ego.theta,
        ego.v,
        ego.psi,
        ego.a_prev,
        ego.rho_prev,
        float(state.has_entered_stop_region),
        float(state.has_stopped_in_stop_region),
        state.waited * dt,
        view.s,
        view.lateral - route.lane_offsets[view.lane],
        heading_error(view.heading, route, view.s),
        float(view.lane),
        route.junction_length - (view.s - view.length),
        route.to_goal(view.x, view.y),
    ]
    values += map(atoms.__getitem__, ATOMS)  # bools: np.fromiter makes them 1.0 / 0.0, as float() would
    x, y = view.x, view.y
    for i in nearest_first(view, others, MAX_VEHICLES):
        o = others[i]
        values += (
            1.0,
            x - o.x,
            y - o.y,
            o.speed,
            o.accel,
            other_states[i].waited * dt,
            float(o.route is not route),
            o.s,
        )
    values += [0.0] * (SIZE - len(values))
    return np.fromiter(values, np.float32, SIZE)  # as np.array(values, np.float32), without its shape discovery
