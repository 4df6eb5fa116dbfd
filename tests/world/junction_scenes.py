"""Placed scenes at junction B1 of the generated grids (`conftest.GENERATED`), shared by the tests of
the rules, the observation and the LTL at any junction."""

from __future__ import annotations

from wisemove_sumo.world import World, WorldConfig

AT_THE_LINE = {"lane": 0, "s": -2.0, "speed": 0.0}
"""The ego at rest in its stop region."""
WAIT = (0.0, 0.0)
"""The ego's control in these scenes: it stays where it is."""


def world_at(net, ego_route, **fields) -> World:
    """A world at the grid's centre junction B1, the goal 30 m along the ego's outgoing edge."""
    return World(WorldConfig(net_file=net, junction="B1", ego_route=ego_route, goal_distance=30.0, **fields))
