"""The ego's right of way at any junction from its rule module (`junctions.registry.rule_for`).

Each step the world's own state becomes a `junctions.situation.Situation`: every vehicle on the
link its route and lane take (the link from its incoming lane onto its route's outgoing edge), at
its distance to that link's stop line (`-s`), with SUMO's waiting clock as the world counts it
(`DiscreteState.waited`) and whether it has stopped at its line; the signals are read live from
SUMO (`junctions.observe.signals`: static and actuated programs, `g` and yellow included). The
ego's Approach comes from the world, not from `vehicle.getNextLinks`, which does not follow a
`moveToXY` ego. The rule then says whether the ego must stop, may go, and which NPCs to hold.

The rule also gives the atoms of the general junction's rules (`rule_atoms`: `intersection_is_clear`
as "no foe shares a conflict area with the ego's path", `red_light`, `priority_foe_in_gap`; see
`world.traffic_rules`).

The packaged networks keep the predicates their figures were made with (`predicates.first_in_line`
and `priority_road_clear`, `right_of_way.npcs_to_hold`); every other junction uses this.
"""

from __future__ import annotations

from collections.abc import Sequence, Set

from wisemove_sumo.errors import NetworkShapeError
from wisemove_sumo.world.intersection import Intersection
from wisemove_sumo.world.junctions.logic import RED_STATES, Junction
from wisemove_sumo.world.junctions.observe import signals
from wisemove_sumo.world.junctions.registry import rule_for
from wisemove_sumo.world.junctions.rules import JunctionRule
from wisemove_sumo.world.junctions.sharing import sharing_foes
from wisemove_sumo.world.junctions.situation import Approach, Situation
from wisemove_sumo.world.traffic_bounds import TrafficBounds
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView

_new_tuple = tuple.__new__
"""Builds the named tuple `Approach` from its fields in order, without its `__new__`'s keyword handling."""


class Arbiter:
    """One junction's rule and the map from (route, lane) to its links."""

    def __init__(self, junction: Junction, intersection: Intersection, bounds: TrafficBounds):
        """
        Raises:
            UnsupportedJunctionError: the junction's type has no rule.
            NetworkShapeError: a route's lane has no link onto its outgoing edge.
        """
        self.rule: JunctionRule = rule_for(junction, bounds)
        self.junction = junction
        self.signalised = any(link.tls for link in junction.links)
        self.links: dict[tuple[str, int], int] = {}
        """(route id, incoming lane) -> index of the link that lane takes onto the route's outgoing edge."""
        for route_id, path in intersection.routes.items():
            lanes = intersection.route_lanes[route_id]
            for lane in range(len(path.lane_offsets)):
                nearest = min(lanes, key=lambda own: (abs(own - lane), own))  # a lane that does not turn there
                link = next(
                    (
                        k
                        for k in junction.links
                        if k.from_lane == f"{path.incoming.edge}_{nearest}" and k.to_edge == path.outgoing.edge
                    ),
                    None,
                )
                if link is None:
                    raise NetworkShapeError(
                        f"Route {route_id!r}: lane {nearest} of {path.incoming.edge!r} has no link onto "
                        f"{path.outgoing.edge!r} at junction {junction.id!r}."
                    )
                self.links[(route_id, lane)] = link.index

    def approach(self, view: VehicleView, state: DiscreteState, dt: float) -> Approach | None:
        """The vehicle on its link, or None once its rear has left the junction."""
        route = view.route
        if view.s - view.length > route.junction_length:
            return None
        return _new_tuple(
            Approach,
            (
                view.vid,
                self.links[(route.route_id, view.lane)],
                -view.s,
                view.speed,
                max(state.waited, 0) * dt,
                view.length,
                state.has_stopped_in_stop_region,
            ),
        )

    def situation(
        self,
        ego: VehicleView,
        ego_state: DiscreteState,
        others: Sequence[VehicleView],
        other_states: Sequence[DiscreteState],
        dt: float,
    ) -> Situation | None:
        """This step at the junction, or None once the ego has left it."""
        approach = self.approach
        me = approach(ego, ego_state, dt)
        if me is None:
            return None
        seen = tuple([a for v, s in zip(others, other_states, strict=True) if (a := approach(v, s, dt)) is not None])
        return Situation(me, seen, signals(self.junction) if self.signalised else {})

    def rule_atoms(self, situation: Situation | None, inside: Set[str], ego_inside: bool) -> tuple[bool, bool, bool]:
        """(intersection_is_clear, red_light, priority_foe_in_gap) at this step (`predicates.JUNCTION_ATOMS`):
        no vehicle shares a conflict area with the ego's path (`sharing.sharing_foes`; `inside`: the
        ids of the vehicles with some part in the junction); the ego's link shows `r` or `u`; the
        ego, not in the junction (`ego_inside` false), has a threat within the critical gap (the
        rule's `threats`). Once the ego has left the junction (`situation` None): clear, no red, no threat."""
        if situation is None:
            return True, False, False
        rule = self.rule
        clear = not sharing_foes(self.junction, situation, inside)
        red = rule.state(situation, situation.ego.link) in RED_STATES
        return clear, red, not ego_inside and bool(rule.threats(situation))
