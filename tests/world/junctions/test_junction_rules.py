"""Each junction rule on real SUMO: vehicles placed by API on a generated grid, the rule's answers
read from the situation `observe` sees, a true and a false case side by side."""

from __future__ import annotations

import libsumo

from wisemove_sumo.world.junctions.logic import Junction, Link
from wisemove_sumo.world.junctions.observe import observe, signals
from wisemove_sumo.world.junctions.registry import rule_for


def straight(junction: Junction, state: str) -> Link:
    return next(k for k in junction.links if k.direction == "s" and k.state == state)


def from_edge(junction: Junction, edge: str, direction: str) -> Link:
    return next(k for k in junction.links if k.from_edge == edge and k.direction == direction)


def test_a_stop_sign_means_stop_and_the_priority_road_does_not(place):
    p = place("priority_stop")
    rule = rule_for(p.junction)
    stop, major = straight(p.junction, "s"), straight(p.junction, "M")
    p.add("ego", stop, 3.0, hold=True)
    p.add("major", major, 30.0, 8.0)
    p.step()
    at_stop, on_major = observe(p.junction, "ego"), observe(p.junction, "major")
    assert not at_stop.ego.has_stopped and rule.must_stop(at_stop) and not rule.may_go(at_stop)
    assert rule.npcs_to_hold(at_stop) == frozenset()
    assert not rule.must_stop(on_major) and rule.may_go(on_major)
    assert rule.npcs_to_hold(on_major) == {"ego"}


def test_stop_sign_then_go_once_stopped_and_the_major_road_is_clear(place):
    p = place("priority_stop")
    rule = rule_for(p.junction)
    p.add("ego", straight(p.junction, "s"), 1.0, hold=True)
    p.step(3)
    stopped = observe(p.junction, "ego")
    assert stopped.ego.has_stopped and rule.must_stop(stopped) and rule.may_go(stopped)


def test_all_way_stop_turn_goes_to_the_longest_wait(place):
    p = place("allway_stop")
    rule = rule_for(p.junction)
    ego_link = straight(p.junction, "w")
    foe_link = p.junction.links[min(ego_link.foes)]
    p.add("ego", ego_link, 1.0, hold=True)
    p.step(10)
    p.add("foe", foe_link, 1.0, hold=True)
    p.step(10)
    ego_first, foe_view = observe(p.junction, "ego"), observe(p.junction, "foe")
    assert ego_first.ego.waiting > foe_view.ego.waiting > 0.0
    assert rule.must_stop(ego_first) and rule.may_go(ego_first)
    assert rule.npcs_to_hold(ego_first) == {"foe"}
    assert not rule.may_go(foe_view) and rule.npcs_to_hold(foe_view) == frozenset()
    assert rule.priority_links(foe_view) == {ego_link.index}


def test_red_light_stops_and_green_goes(place):
    p = place("traffic_light")
    rule = rule_for(p.junction)
    p.step()
    now = signals(p.junction)
    red = next(k for k in p.junction.links if now[k.index] == "r" and k.direction == "s")
    green = next(k for k in p.junction.links if now[k.index] == "G" and k.direction == "s")
    p.add("ego-red", red, 20.0, 5.0)
    p.add("ego-green", green, 20.0, 5.0)
    p.step()
    at_red, at_green = observe(p.junction, "ego-red"), observe(p.junction, "ego-green")
    assert at_red.signals[red.index] == "r" and at_green.signals[green.index] == "G"
    assert rule.must_stop(at_red) and not rule.may_go(at_red)
    assert not rule.must_stop(at_green) and rule.may_go(at_green)


def test_permissive_left_turn_yields_to_oncoming_straight_traffic(place):
    p = place("traffic_light")
    rule = rule_for(p.junction)
    p.step()
    now = signals(p.junction)
    left = next(k for k in p.junction.links if now[k.index] == "g" and k.direction == "l")
    oncoming = next(
        p.junction.links[j] for j in sorted(left.response) if p.junction.links[j].direction == "s" and now[j] == "G"
    )
    p.add("ego", left, 2.0, hold=True)
    p.add("oncoming", oncoming, 25.0, 10.0)
    p.step()
    busy = observe(p.junction, "ego")
    assert oncoming.index in rule.priority_links(busy)
    assert [t.vid for t in rule.threats(busy)] == ["oncoming"] and not rule.may_go(busy)
    p.session.reset()
    p.add("ego", left, 2.0, hold=True)
    p.step()
    free = observe(p.junction, "ego")
    assert not rule.must_stop(free) and rule.threats(free) == () and rule.may_go(free)


def test_right_before_left_yields_to_the_right_only(place):
    p = place("right_before_left")
    rule = rule_for(p.junction)
    ego_link = next(k for k in p.junction.links if k.direction == "s")
    right = next(p.junction.links[j] for j in sorted(ego_link.response) if p.junction.links[j].direction == "s")
    left = next(k for k in p.junction.links if k.direction == "s" and ego_link.index in k.response)
    assert left.index not in ego_link.response
    p.add("ego", ego_link, 10.0, 5.0)
    p.add("from-right", right, 20.0, 8.0)
    p.step()
    yielding = observe(p.junction, "ego")
    assert [t.vid for t in rule.threats(yielding)] == ["from-right"] and not rule.may_go(yielding)
    p.session.reset()
    p.add("ego", ego_link, 10.0, 5.0)
    p.add("from-left", left, 20.0, 8.0)
    p.step()
    going = observe(p.junction, "ego")
    assert rule.threats(going) == () and rule.may_go(going)
    assert not rule.must_stop(going)


def test_priority_road_car_inside_the_gap_means_yield_outside_it_go(place):
    p = place("priority")
    rule = rule_for(p.junction)
    minor = straight(p.junction, "m")
    major = next(p.junction.links[j] for j in sorted(minor.response) if p.junction.links[j].direction == "s")
    p.add("ego", minor, 2.0, hold=True)
    p.add("near", major, 30.0, 10.0)
    p.step()
    near = observe(p.junction, "ego")
    (threat,) = rule.threats(near)
    assert threat.vid == "near" and threat.arrival < threat.gap == 6.5 and not rule.may_go(near)
    p.session.reset()
    p.add("ego", minor, 2.0, hold=True)
    p.add("far", major, 100.0, 0.0)
    p.step()
    far = observe(p.junction, "ego")
    assert [o.vid for o in far.others] == ["far"] and rule.threats(far) == () and rule.may_go(far)


def test_yellow_stops_an_ego_that_can_stop_and_not_one_that_cannot(place):
    p = place("traffic_light")
    rule = rule_for(p.junction)
    link = next(k for k in p.junction.links if k.direction == "s")
    tls = link.tls
    state = libsumo.trafficlight.getRedYellowGreenState(tls)
    yellow = "".join("y" if i == link.tls_index else c for i, c in enumerate(state))
    p.add("far", link, 40.0, 10.0)
    p.step()
    libsumo.trafficlight.setRedYellowGreenState(tls, yellow)
    far = observe(p.junction, "far")
    assert far.signals[link.index] == "y" and far.ego.distance >= far.ego.speed**2 / 6.0
    assert rule.must_stop(far) and not rule.may_go(far)
    p.session.reset()
    p.add("close", link, 8.0, 10.0)
    p.step()
    libsumo.trafficlight.setRedYellowGreenState(tls, yellow)
    close = observe(p.junction, "close")
    assert close.signals[link.index] == "y" and close.ego.distance < close.ego.speed**2 / 6.0
    assert not rule.must_stop(close) and rule.may_go(close)


def test_an_actuated_light_is_read_each_step_as_sumo_runs_it(place):
    """The ego's signal is the one `vehicle.getNextTLS` reports, and the answers follow it through
    the program's phases: stop from red to green, go at green."""
    p = place("actuated")
    rule = rule_for(p.junction)
    link = next(k for k in p.junction.links if k.direction == "s")
    p.add("ego", link, 20.0, hold=True)
    seen = set()
    for _ in range(900):
        p.step()
        situation = observe(p.junction, "ego")
        state = situation.signals[link.index]
        ((_, _, _, next_state),) = libsumo.vehicle.getNextTLS("ego")
        assert state == next_state
        seen.add(state)
        assert rule.must_stop(situation) is (state in "ryY" or state == "u")
        assert rule.may_go(situation) is (state in "Gg")  # nobody else is about
    assert {"G", "r"} <= seen and seen & {"y", "Y"}
