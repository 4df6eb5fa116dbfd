"""Who shares a conflict area with the ego's path (phi2's `intersection_is_clear` at a general
junction, `junctions.sharing`), on the generated priority grid's centre: a foe in the junction
until its rear is a lane width past the conflict point, not while it stands short of the point, and
never a vehicle on a link that is no foe of the ego's."""

from __future__ import annotations

import pytest

from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.sharing import clear_margin, sharing_foes
from wisemove_sumo.world.junctions.situation import Approach, Situation

LENGTH = 5.0


def link(junction: Junction, from_edge: str, to_edge: str) -> Link:
    return next(k for k in junction.links if (k.from_edge, k.to_edge) == (from_edge, to_edge))


@pytest.fixture
def centre(nets) -> Junction:
    return read_junctions(nets["priority"])["B1"]


def shared(junction: Junction, ego: Link, other: Link, front: float, speed: float, inside: bool = True) -> bool:
    """Whether `other`, its front `front` m past its stop line at `speed`, shares a conflict area with the ego."""
    situation = Situation(
        Approach("ego", ego.index, -1.0, 5.0, length=LENGTH),
        (Approach("npc", other.index, -front, speed, length=LENGTH),),
    )
    return sharing_foes(junction, situation, {"npc"} if inside else set()) == ("npc",)


def test_a_crossing_foe_shares_its_conflict_area_until_its_rear_is_a_lane_width_past_it(centre):
    ego, foe = link(centre, "B0B1", "B1B2"), link(centre, "A1B1", "B1C1")
    assert foe.index in ego.foes
    (area,) = [a for a in centre.conflicts[ego.index] if a.foe == foe.index]
    margin = clear_margin(centre, ego.index)
    assert margin == ego.width > 0.0
    assert shared(centre, ego, foe, front=0.5, speed=6.0)  # moving towards the point
    assert shared(centre, ego, foe, front=area.foe_s + LENGTH + margin - 0.1, speed=6.0)  # rear not yet clear
    assert not shared(centre, ego, foe, front=area.foe_s + LENGTH + margin + 0.1, speed=6.0)  # cleared
    assert not shared(centre, ego, foe, front=0.5, speed=6.0, inside=False)  # not in the junction


def test_a_foe_standing_short_of_the_conflict_point_does_not_share_it_one_standing_on_it_does(centre):
    ego, foe = link(centre, "B0B1", "B1B2"), link(centre, "A1B1", "B1C1")
    (area,) = [a for a in centre.conflicts[ego.index] if a.foe == foe.index]
    assert not shared(centre, ego, foe, front=area.foe_s - 0.5, speed=0.0)
    assert shared(centre, ego, foe, front=area.foe_s - 0.5, speed=0.5)
    assert shared(centre, ego, foe, front=area.foe_s + 0.5, speed=0.0)


def test_a_vehicle_on_a_link_that_is_no_foe_never_shares_the_egos_path(centre):
    ego = link(centre, "B0B1", "B1B2")
    for other in (link(centre, "B2B1", "B1A1"), link(centre, "B2B1", "B1B0"), ego):  # right turn, straight, own
        assert other.index not in ego.foes
        assert not shared(centre, ego, other, front=3.0, speed=5.0)
