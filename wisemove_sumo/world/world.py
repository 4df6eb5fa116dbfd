"""The SUMO intersection world: the ego's bicycle model injected into SUMO, the rest SUMO-driven.

One step: control (a, rho) -> bicycle model -> `moveToXY` -> `simulationStep` -> read every
vehicle -> discrete states -> atoms -> traffic-rule monitors -> outcome and observation. The ego
is placed by `moveToXY` before every step: a step without it lets SUMO's driver model move the
ego (SUMO 1.28).
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import MappingProxyType
from typing import Any

import libsumo
import numpy as np

from wisemove_sumo.errors import (
    EpisodeOverError,
    InvalidActionError,
    ScenarioError,
    WorldClosedError,
)
from wisemove_sumo.verifier import MonitorBank, Verdict
from wisemove_sumo.world import bicycle, observation
from wisemove_sumo.world.arbiter import Arbiter
from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.episode import EpisodeState, Outcome
from wisemove_sumo.world.insertion import insert
from wisemove_sumo.world.intersection import Intersection, api_routes, load_intersection
from wisemove_sumo.world.junctions.logic import STOP_STATES
from wisemove_sumo.world.junctions.network import read_junctions
from wisemove_sumo.world.junctions.rules import JunctionRule, at_line
from wisemove_sumo.world.junctions.situation import Situation
from wisemove_sumo.world.movements import check_start_range
from wisemove_sumo.world.network_mode import NetworkMode, network_reach
from wisemove_sumo.world.network_setup import is_packaged, world_network
from wisemove_sumo.world.observation import ObservationInputs
from wisemove_sumo.world.predicates import (
    Flags,
    LeaderView,
    ego_atoms,
    first_in_line,
    priority_road_clear,
    read_vehicles,
)
from wisemove_sumo.world.right_of_way import check_ego_approach, npcs_to_hold
from wisemove_sumo.world.scenario import (
    ScenarioBuilder,
)
from wisemove_sumo.world.session import SUMO_ERRORS, SumoSession
from wisemove_sumo.world.snapshot import Snapshot
from wisemove_sumo.world.swig import swig as _swig
from wisemove_sumo.world.traffic import Traffic
from wisemove_sumo.world.traffic_bounds import traffic_bounds
from wisemove_sumo.world.traffic_rules import atom_names, monitored_properties, rule_of
from wisemove_sumo.world.vehicles import EGO_ID, DiscreteState, Pose, VehicleView

__all__ = ["EGO_ID", "EpisodeOverError", "EpisodeState", "Guard", "Outcome", "World"]

Guard = Callable[[tuple[float, float]], tuple[float, float]]
"""What the envs put between a controller and `World.advance`: the physical (a, rho) proposed in,
the one to apply out (the runtime shield's `Shield.apply`)."""

log = logging.getLogger(__name__)
KEEP_ROUTE = 2
"""moveToXY's keepRoute bits: 1 = stay on the route, 2 = the exact position (also off the road),
4 = ignore lane permissions. 2 it is: with 1, a probe on SUMO 1.28 left the ego stuck up to 82 m
from the point asked for, and the ego must be able to leave the road (`out_of_road`)."""
_world_tokens = itertools.count()

WORLD_VERSION = 4
"""Goes up when the same seed and actions give other episodes, so that stored runs and results of
another version are never resumed or mixed in and say so (`experiments.fingerprint`); what each
version changed is in docs/history.md."""

NPC_TYPE = "aggressive"
"""The vType of the paper's NPCs (the default profile's); `World.npc_profiles` names each NPC's profile."""


GETTERS = tuple(_swig("vehicle", name) for name in ("getPosition", "getAngle", "getSpeed", "getAcceleration"))
"""What the world reads of every NPC every step (`bench world` times its bare loop with them too)."""
move_to_xy = _swig("vehicle", "moveToXY")
arrived_ids = _swig("simulation", "getArrivedIDList")
_colliding_count = _swig("simulation", "getCollidingVehiclesNumber")


class World:
    """The intersection episode: `reset`, then `step((a, rho))` until `outcome` is not RUNNING.

    Reuse a World across episodes: a reset only reloads SUMO's empty state. Worlds of one process
    take turns on its one libsumo simulation (see `session`); for parallel envs use one process
    each. Also a context manager.

    >>> with World() as world:                                    # doctest: +SKIP
    ...     obs = world.reset(seed=0)
    ...     while world.outcome is Outcome.RUNNING:
    ...         obs = world.step((1.0, 0.0))
    """

    def __init__(self, config: WorldConfig | None = None):
        given = config or WorldConfig()
        self.network_source = Path(given.net_file)
        """The network the configuration named (`config.net_file` is the one SUMO runs: its cut-out
        if it is not packaged, see `network_setup`)."""
        self.config = cfg = world_network(given)
        self.intersection: Intersection = load_intersection(
            cfg.net_file,
            cfg.route_file,
            cfg.junction,
            cfg.ego_route,
            cfg.goal_distance,
            # the ego's rear too: a front bumper at the range's far end has the car behind it
            reach=network_reach(cfg) if cfg.background_routes else cfg.ego.length - cfg.ego_start_s[0],
            turn_shares=None if cfg.turn_shares is None else cfg.turn_shares.as_mapping(),
        )
        self.traffic = traffic_bounds(self.config, max(self.intersection.edge_speeds.values()))
        """How fast the NPCs can get (the critical gap and the shield assume no faster)."""
        self._ego_route = self.intersection.routes[self.intersection.ego_route]
        self._arbiter: Arbiter | None = None
        """The junction's rule (`arbiter`); None on the packaged networks, which keep their predicates."""
        if is_packaged(cfg.net_file):
            check_ego_approach(self._ego_route)
        else:
            junction = read_junctions(cfg.net_file)[self.intersection.junction_id]
            self._arbiter = Arbiter(junction, self.intersection, self.traffic)
        check_start_range(self._ego_route, cfg.ego_start_s, cfg.ego.length)
        self._traffic = Traffic(cfg, self.intersection)
        self.network: NetworkMode | None = None
        """The whole-network mode's session and reading (`network_mode`); None in the cut-out."""
        if cfg.background_routes:
            self.network = NetworkMode(cfg, self.intersection)
            self._session = self.network.session
        else:
            self._session = SumoSession.join(self.config, api_routes(self.intersection))
        self._token = next(_world_tokens)
        self._parked: Snapshot | None = None
        self._scenarios = ScenarioBuilder(self.config, self.intersection)
        self._seen: dict[str, tuple[Pose, VehicleView, Flags]] = {}
        """Each vehicle's last pose, view and flags (`read_vehicles`: a standing vehicle keeps them)."""
        self.rng = np.random.default_rng()
        """The generator of the random parts of a scenario; `reset(seed=...)` replaces it."""
        packaged = self._arbiter is None
        self.atom_names = atom_names(packaged)
        """The atoms this world computes, in its monitors' bit order (`traffic_rules.atom_names`)."""
        self._fresh_rules = MonitorBank(monitored_properties(packaged), atoms=self.atom_names)
        """The world's traffic rules (`traffic_rules.monitored_properties`), never stepped: every
        episode's monitors are an O(1) copy of it."""
        self._episode = EpisodeState(rules=self._fresh_rules.copy())
        self._imagining = 0
        self._closed = False

    # -- episode -----------------------------------------------------------------------------
    def reset(self, seed: int | None = None, scenario: Mapping[str, Any] | None = None) -> np.ndarray:
        """Starts an episode: placements from `scenario`, the rest drawn from the seeded RNG.

        A position written in `scenario` (the ego's lane and s, an NPC's route, lane and s) is set
        up as given, whatever its speed, as long as it does not overlap another vehicle: SUMO's
        insertion checks (room to brake behind a leader, distance to the junction) are skipped for
        it. Drawn placements keep the generator's safe gaps and SUMO's checks.

        Args:
            seed: reseeds the world's RNG; None continues its stream.
            scenario: exact placements (see `wisemove_sumo.world.scenario`).

        Raises:
            ScenarioError: a placement is impossible (overlap, off the network, unknown route,
                bad lane) or SUMO refuses to insert a drawn vehicle of a scenario.
        """
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        ego, npcs = self._scenarios.build(scenario, self.rng)
        first_arrivals = self._traffic.first_arrivals(self.rng)
        self._claim()
        force = False
        if self.network is not None:  # the city's traffic is where it is: the ego goes in unchecked
            ego, force = dataclasses.replace(ego, fixed=True), True
        while True:
            self._unsubscribe()
            self._session.reset()
            episode = self._episode = EpisodeState(
                rules=self._fresh_rules.copy(),
                next_arrival=first_arrivals,
                arrival_queues=((),) * len(first_arrivals),
            )
            refused = insert(episode, ego, npcs, force, self.config, self.intersection, self._traffic)
            if not refused:
                break
            # A refused insertion leaves SUMO's insertion control stuck even across loadState
            # (SUMO 1.28): only a restart clears it. Refusals are rare (the generator keeps safe gaps).
            self._session.restart()
            placements = {EGO_ID: ego, **{f"npc{i}": p for i, p in enumerate(npcs)}}
            if not force and any(placements[vid].fixed for vid in refused):
                force = True  # the user's placements are facts: insert them without SUMO's checks
                continue
            if EGO_ID in refused and not ego.fixed:
                # SUMO's insertion checks need not bind the ego, which the bicycle model drives: a
                # drawn start just before a junction on its approach ("unpriorised junction too
                # close") is inserted as a user's placement is, rather than ending the episode.
                ego, force = dataclasses.replace(ego, fixed=True), True
                continue
            starts = self._scenarios.describe_refusals([placements[v] for v in refused], list(placements.values()))
            if scenario is not None or EGO_ID in refused:
                raise ScenarioError(
                    f"{starts[0]}: SUMO refused to insert it there at that speed (too close to another "
                    "vehicle or to its stop line to brake in time); give it more room or less speed."
                )
            log.warning(
                "SUMO refused to insert %s in the scenario %r; the episode runs without them. SUMO inserts a "
                "vehicle only where it and the vehicle behind it can brake in time: give the NPCs more room "
                "(`npc_gap`, `npc_headway`), less speed (`npc_speed`) or fewer of them (`npc_count`).",
                ", ".join(starts),
                self.config.name,
            )
            npcs = [p for i, p in enumerate(npcs) if f"npc{i}" not in refused]
        episode.npc_states = {vid: DiscreteState() for vid in episode.npc_routes}
        episode.started = True
        if self.network is not None:
            self.network.nearby.subscribe()
        self._read_state()
        return self.observation

    def step(self, action: Sequence[float] | np.ndarray) -> np.ndarray:
        """Advances the world by dt with ego control `action = (a, rho)` and returns the observation.

        Raises:
            EpisodeOverError: the episode has ended (see `outcome`); call `reset`.
            InvalidActionError: (a ValueError) a or rho is not finite.
        """
        self.advance(action)
        return self.observation

    def advance(self, action: Sequence[float] | np.ndarray) -> None:
        """`step` without building the observation, for callers that read the world otherwise:
        options select their own features, and the observation is about a tenth of a step.
        `observation` still builds it on demand."""
        if not self._episode.started or self._episode.outcome is not Outcome.RUNNING:
            raise EpisodeOverError(f"The episode is over ({self._episode.outcome.value}); call reset() before step().")
        a, rho = float(action[0]), float(action[1])
        if not (math.isfinite(a) and math.isfinite(rho)):
            raise InvalidActionError(f"World.step: action must be finite, got {tuple(action)!r}.")
        if self._session.owner is not self:
            self._claim()  # may bring back the parked episode: read `_episode` only after this
        episode = self._episode
        cfg = self.config
        before = episode.require_ego()
        previous_accel = before.a_prev
        episode.ego = ego = bicycle.step(before, a, rho, cfg.dt, cfg.ego)
        episode.jerk = (ego.a_prev - previous_accel) / cfg.dt
        x, y = bicycle.front_bumper(ego, cfg.ego)
        lane = self._ego_route.nearest_lane(self._ego_route.lateral(x, y))
        try:
            move_to_xy(EGO_ID, "", lane, x, y, math.degrees(ego.theta), KEEP_ROUTE)
            entering = self._traffic.arrive(episode, self.rng) if self._traffic.lanes else ()
            libsumo.simulationStep()
            for vid in arrived_ids():
                episode.npc_routes.pop(vid, None)
                episode.npc_states.pop(vid, None)
                episode.npc_profiles.pop(vid, None)
            if entering:
                self._traffic.entered(episode, entering, self._report_level)
            if _colliding_count():
                self._log_npc_collisions()
            episode.step_count += 1
            self._read_state()
        except SUMO_ERRORS as err:
            log.error(
                "SUMO failed at step %d of the episode: %s; the episode is truncated and SUMO restarted.",
                episode.step_count,
                err,
            )
            self._session.restart()
            episode.outcome = Outcome.SUMO_ERROR

    # -- reading the state -------------------------------------------------------------------
    def _unsubscribe(self) -> None:
        """Ends the whole-network mode's subscription before a load (see `network_mode`)."""
        if self.network is not None:
            self.network.nearby.unsubscribe()

    def _poses(self, ego_state: BicycleState) -> list[Pose]:
        """The ego's pose, then every NPC's from SUMO in `npc_routes` order."""
        front = bicycle.front_bumper(ego_state, self.config.ego)
        get_position, get_angle, get_speed, get_accel = GETTERS
        routes, radians = self.intersection.routes, math.radians
        poses: list[Pose] = [(EGO_ID, self._ego_route, front, ego_state.theta, ego_state.v, ego_state.a_prev)]
        poses += [
            (vid, routes[route], get_position(vid), radians(get_angle(vid)), get_speed(vid), get_accel(vid))
            for vid, route in self._episode.npc_routes.items()
        ]
        return poses

    def _read_state(self) -> None:
        episode = self._episode
        ego_model = episode.require_ego()
        intersection = self.intersection
        size = self.config.ego
        if self.network is None:
            poses = self._poses(ego_model)
            views, all_flags, near, leader = read_vehicles(poses, size.length, size.width, intersection, self._seen)
            near_views = [views[1 + i] for i in near]
        else:
            views, all_flags, near_views, leader = self.network.read(ego_model, episode)
        ego, others = views[0], views[1:]
        ego_flags, other_flags = all_flags[0], all_flags[1:]
        episode.ego_state = ego_state = episode.ego_state.advance(
            ego_flags.in_stop_region, ego_flags.halting, ego_flags.stopped
        )
        states = episode.npc_states
        other_states = []
        for vid, f in zip(episode.npc_routes, other_flags, strict=True):  # `others` is in `npc_routes` order
            state = states[vid]
            if f.in_stop_region or state.waited >= 0:  # else `advance` would return the state itself
                states[vid] = state = state.advance(f.in_stop_region, f.halting, f.stopped)
            other_states.append(state)
        highest_priority = ego_first = episode.highest_priority
        held: frozenset[str] = frozenset()
        atom_flags = ego_flags
        arbiter = self._arbiter
        situation = None
        if arbiter is None:
            if not highest_priority:
                ego_first = first_in_line(ego_state, ego_flags, others, other_states, other_flags)
                highest_priority = ego_first and priority_road_clear(others, self.traffic)
                episode.highest_priority = highest_priority
        else:
            situation = arbiter.situation(ego, ego_state, others, other_states, self.config.dt)
            highest_priority, held, stop_sign = self._arbitrate(arbiter.rule, situation)
            if not stop_sign:  # phi1 is the stop sign's rule: elsewhere no stop region (`traffic_rules`)
                atom_flags = ego_flags._replace(in_stop_region=False)
            inside = {o.vid for o, f in zip(others, other_flags, strict=True) if f.in_intersection}
            clear, red, threat = arbiter.rule_atoms(situation, inside, ego_flags.in_intersection)
        atoms = ego_atoms(
            ego,
            ego_state,
            atom_flags,
            highest_priority,
            others,
            other_flags,
            leader,
            intersection,
            near_views,
            None if arbiter is None else clear,
        )
        if arbiter is not None:
            atoms["red_light"], atoms["priority_foe_in_gap"] = red, threat
        episode.atoms = atoms
        episode.view, episode.others, episode.other_flags = ego, others, other_flags
        episode.leader = leader
        if self._arbiter is None:
            held = npcs_to_hold(ego, atoms, others, other_flags, ego_first, exempt=episode.defiant)
        self._hold(held)
        self._update_outcome(atoms)
        episode.observation = None
        episode.observation_inputs = ObservationInputs(
            ego_model, ego, ego_state, atoms, others, other_states, self.config.dt
        )

    def _arbitrate(self, rule: JunctionRule, situation: Situation | None) -> tuple[bool, frozenset[str], bool]:
        """(highest_priority, the NPCs to hold, whether the ego's link has a stop sign: `s` or `w`)
        from the junction's rule (`situation` None: the ego has left the junction). The way is
        gained at the line or inside the junction (`rules.at_line`), and latched."""
        episode = self._episode
        if situation is None:
            return episode.highest_priority, frozenset(), False
        if not episode.highest_priority and (situation.ego.in_junction or at_line(situation.ego)):
            episode.highest_priority = rule.may_go(situation)
        stop_sign = rule.state(situation, situation.ego.link) in STOP_STATES
        return episode.highest_priority, rule.npcs_to_hold(situation) - episode.defiant, stop_sign

    def _update_outcome(self, atoms: dict[str, bool]) -> None:
        episode = self._episode
        rules = episode.rules
        verdicts = rules.step(rules.bits(atoms))
        if atoms["collision"]:
            episode.outcome = Outcome.COLLISION
        elif Verdict.FALSE in verdicts:
            episode.outcome = Outcome.VIOLATION
            episode.violated_property = rules.names[verdicts.index(Verdict.FALSE)]
            episode.violated_rule = rule_of(episode.violated_property)
        elif atoms["out_of_road"]:
            episode.outcome = Outcome.OFF_ROAD
        elif atoms["in_goal_region"] and not atoms["over_speed_limit"]:
            episode.outcome = Outcome.SUCCESS
        elif episode.step_count * self.config.dt >= self.config.timeout - 1e-9:
            episode.outcome = Outcome.TIMEOUT

    def _log_npc_collisions(self) -> None:
        """SUMO's own collision check, as a cross-check: NPC-NPC crashes are logged and counted
        (the ego's are decided by our oriented-box test)."""
        episode = self._episode
        for c in libsumo.simulation.getCollisions():
            if EGO_ID not in (c.collider, c.victim):
                episode.npc_collisions += 1
                log.log(
                    self._report_level,
                    "SUMO reports NPCs %s and %s colliding (%s) at step %d.",
                    c.collider,
                    c.victim,
                    c.type,
                    episode.step_count,
                )

    def _hold(self, held: frozenset[str]) -> None:
        """Holds (speed 0) and releases (speed back to SUMO) NPCs as the right of way demands."""
        episode = self._episode
        if held == episode.held:
            return
        for vid in held - episode.held:
            libsumo.vehicle.setSpeed(vid, 0.0)
        for vid in episode.held - held:
            if vid in episode.npc_routes:
                libsumo.vehicle.setSpeed(vid, -1.0)
        episode.held = held

    # -- snapshots ---------------------------------------------------------------------------
    @contextmanager
    def imagined(self) -> Iterator[None]:
        """Marks steps that look ahead from a snapshot (the planner's simulations, the shield's
        lookahead): what SUMO reports in them is logged at DEBUG, not WARNING, because it is a
        possible future, and one MCTS decision replays the same NPC crash in many of them."""
        self._imagining += 1
        try:
            yield
        finally:
            self._imagining -= 1

    @property
    def imagining(self) -> bool:
        """Inside `imagined()`: these steps are a look ahead, not the episode (counters and logs of
        executed steps skip them)."""
        return self._imagining > 0

    @property
    def _report_level(self) -> int:
        return logging.DEBUG if self._imagining else logging.WARNING

    def snapshot(self) -> Snapshot:
        """Saves the world (SUMO state at full precision plus the Python side) for `restore`."""
        self._claim()
        if self._episode.started:
            self.observation  # noqa: B018  (builds it now, so that the snapshot holds it)
        snap = Snapshot(self._token, self._session.directory, self._episode.copy(), self.rng.bit_generator.state)
        libsumo.simulation.saveState(str(snap.path))
        return snap

    def restore(self, snap: Snapshot) -> np.ndarray:
        """Puts the world back exactly as it was at `snapshot()`; returns that step's observation.

        The restored world is canonical: the same actions after the same restore give the same
        trajectory, SUMO's generator included (`world.sumo_rng`). (The continuation of the world
        that took the snapshot is not always the same: SUMO's state file leaves out the junction's
        record of approaching vehicles and their waiting times, and a reload matched the original
        continuation at only about 75 % of save points on SUMO 1.28.)

        Raises:
            SnapshotError: the snapshot is released or was taken from another World.
        """
        snap.check(self._token)
        self._session.acquire(self)
        if self._parked is not None:  # superseded by the state being restored
            self._parked.release()
            self._parked = None
        self._load(snap)
        return self.observation

    def _load(self, snap: Snapshot) -> None:
        self._unsubscribe()
        self._session.load(snap.path)
        episode = self._episode = snap.episode.copy()
        episode.observation_inputs = None
        self.rng = np.random.default_rng()
        self.rng.bit_generator.state = snap.rng_state
        if episode.started and EGO_ID in libsumo.vehicle.getIDList():
            # loadState puts speedMode and laneChangeMode back to SUMO's defaults (31 and 1621),
            # drops moveToXY control and subscriptions (SUMO 1.28). The ego is re-placed by the
            # moveToXY that precedes every simulationStep; calling it here would leave a pending
            # move that a later loadState turns into a dangling vehicle (a segfault in SUMO 1.28).
            libsumo.vehicle.setSpeedMode(EGO_ID, 0)
            libsumo.vehicle.setLaneChangeMode(EGO_ID, 0)
            if self.network is not None:
                self.network.nearby.subscribe()
        for vid in episode.held:  # speed overrides are not part of SUMO's saved state
            libsumo.vehicle.setSpeed(vid, 0.0)
        for vid, name in episode.npc_profiles.items():  # nor are speed modes (back to 31)
            mode = self._traffic.profiles[name].speed_mode
            if mode is not None:
                libsumo.vehicle.setSpeedMode(vid, mode)

    def park(self) -> None:
        """Called by the session before another world takes the simulation: keep ours aside."""
        if self._episode.started and self._parked is None:
            self._parked = self.snapshot()

    def _claim(self) -> None:
        """Takes the simulation for this world, bringing back its parked state if it has one."""
        if self._closed:
            raise WorldClosedError("This World is closed; make a new one.")
        if self._session.acquire(self) and self._parked is not None:
            parked, self._parked = self._parked, None
            self._load(parked)
            parked.release()

    # -- public state ------------------------------------------------------------------------
    @property
    def scenario_name(self) -> str:
        """The scenario this world runs (`WorldConfig.name`: "paper" by default), for recordings."""
        return self.config.name

    @property
    def npc_profiles(self) -> Mapping[str, str]:
        """Driver profile name of every NPC still on the network, by id (a read-only view)."""
        return MappingProxyType(self._episode.npc_profiles)

    def npc_vtype(self, vid: str) -> str:
        """The SUMO vType of an NPC still on the network (its profile's), for recordings.

        Raises:
            KeyError: no such NPC.
        """
        return self._traffic.profiles[self._episode.npc_profiles[vid]].vtype

    @property
    def arrival_count(self) -> int:
        """NPCs that have arrived (entered at a lane's start) so far this episode."""
        return self._episode.arrival_count

    @property
    def ego(self) -> BicycleState:
        """The ego's continuous state (bicycle model).

        Raises:
            EpisodeOverError: before the first reset.
        """
        return self._episode.require_ego()

    @property
    def outcome(self) -> Outcome:
        """How the episode stands; RUNNING until it ends."""
        return self._episode.outcome

    @property
    def violated_rule(self) -> str | None:
        """Name of the traffic rule whose violation ended the episode, else None."""
        return self._episode.violated_rule

    @property
    def violated_property(self) -> str | None:
        """The monitored property whose verdict went false and ended the episode (`rules.names`: a
        rule, or a part of one such as `phi2_other`; `traffic_rules`), else None."""
        return self._episode.violated_property

    @property
    def step_count(self) -> int:
        """Steps since the episode began."""
        return self._episode.step_count

    @property
    def jerk(self) -> float:
        """Approximate jerk of the last step, (a - a_prev) / dt [m/s^3] (paper, section 2)."""
        return self._episode.jerk

    @property
    def ego_state(self) -> DiscreteState:
        """The ego's discrete state (the paper's z)."""
        return self._episode.ego_state

    @property
    def npc_states(self) -> Mapping[str, DiscreteState]:
        """Discrete state of every NPC still on the network, by id (a read-only view)."""
        return MappingProxyType(self._episode.npc_states)

    @property
    def highest_priority(self) -> bool:
        """The ego's right of way (its turn at the stop and, at a two-way stop, a gap on the priority road),
        latched once gained until the episode ends (see `predicates.first_in_line`, `priority_road_clear`;
        at a junction of another network its rule's `may_go`, see `arbiter`)."""
        return self._episode.highest_priority

    @property
    def arbiter(self) -> Arbiter | None:
        """The junction's rule and link map (read-only use: the shield's checks at any junction);
        None on the packaged networks, which keep their predicates."""
        return self._arbiter

    @property
    def held(self) -> frozenset[str]:
        """NPCs held at their stop line because the ego has the right of way (see `right_of_way`, `arbiter`)."""
        return self._episode.held

    @property
    def npc_collisions(self) -> int:
        """NPC-NPC collisions SUMO reported this episode (a cross-check of the traffic model)."""
        return self._episode.npc_collisions

    @property
    def rules(self) -> MonitorBank:
        """The traffic-rule monitors of the episode (`rules.verdicts`, `rules.names`)."""
        return self._episode.rules

    @property
    def atoms(self) -> Mapping[str, bool]:
        """The truth value of every atom of `atom_names` at the current step (a read-only view:
        options read it several times a step, and each step makes a new mapping, so a view taken
        earlier keeps that step's values)."""
        return MappingProxyType(self._episode.atoms)

    @property
    def observation(self) -> np.ndarray:
        """The last observation (see `wisemove_sumo.world.observation` for the layout).

        Raises:
            EpisodeOverError: before the first reset.
        """
        episode = self._episode
        if episode.observation is None:
            if episode.observation_inputs is None:
                raise EpisodeOverError("There is no observation before the first reset; call reset() first.")
            episode.observation = observation.observe(*episode.observation_inputs)
        return episode.observation

    @property
    def ego_view(self) -> VehicleView:
        """The ego in world and route coordinates.

        Raises:
            EpisodeOverError: before the first reset.
        """
        return self._episode.require_view()

    @property
    def npc_views(self) -> list[VehicleView]:
        """Every NPC still on the network, in world and route coordinates."""
        return list(self._episode.others)

    @property
    def leader(self) -> LeaderView | None:
        """The vehicle ahead in the ego's lane and the gap to it (see `predicates.find_leader`)."""
        leader = self._episode.leader
        if leader is None:
            return None
        return LeaderView(self._episode.others[leader.other_index], leader.gap)

    @property
    def npc_flags(self) -> list[Flags]:
        """Per-NPC stop-region / intersection / stopped facts, aligned with `npc_views`."""
        return list(self._episode.other_flags)

    @property
    def time(self) -> float:
        """Simulated time since the episode began [s]."""
        return self._episode.step_count * self.config.dt

    @property
    def terminated(self) -> bool:
        """The episode ended by success, collision, violation or leaving the road."""
        return self._episode.outcome not in (Outcome.RUNNING, Outcome.TIMEOUT, Outcome.SUMO_ERROR)

    @property
    def truncated(self) -> bool:
        """The episode ran out of time, or SUMO failed inside it."""
        return self._episode.outcome in (Outcome.TIMEOUT, Outcome.SUMO_ERROR)

    def close(self) -> None:
        """Leaves the SUMO session (the last world to leave ends it); safe to call twice."""
        if self._parked is not None:
            self._parked.release()
            self._parked = None
        if not self._closed:
            self._closed = True
            self._session.leave(self)

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
