"""The SUMO intersection world: the ego's bicycle model injected into SUMO, the rest SUMO-driven.

One step (DESIGN 1): control (a, rho) -> bicycle model -> `moveToXY` -> `simulationStep` -> read
every vehicle -> discrete states -> atoms -> traffic-rule monitors -> outcome and observation.
"""

from __future__ import annotations

import enum
import itertools
import logging
import math
from typing import Any, Mapping, Sequence

import libsumo
import numpy as np

from wisemove_sumo.errors import ScenarioError, WiseMoveError
from wisemove_sumo.verifier import MonitorBank, Verdict
from wisemove_sumo.world import bicycle, observation
from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.config import WorldConfig
from wisemove_sumo.world.intersection import Intersection, load_intersection
from wisemove_sumo.world.predicates import ATOMS, TRAFFIC_RULES, Flags, ego_atoms, find_leader, flags, has_priority_now
from wisemove_sumo.world.right_of_way import npcs_to_hold
from wisemove_sumo.world.scenario import EGO_ROUTE, Placement, ScenarioBuilder
from wisemove_sumo.world.session import SUMO_ERRORS, SumoSession
from wisemove_sumo.world.snapshot import Snapshot, WorldState
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView, make_view

log = logging.getLogger(__name__)
KEEP_ROUTE = 2
"""moveToXY mode: the exact position, also off the road (SUMO_NOTES)."""
_world_tokens = itertools.count()

EGO_ID = "ego"
EGO_TYPE = "ego"
NPC_TYPE = "aggressive"
OUTGOING_ROUTE = "{}@out"
"""SUMO route of an NPC placed past the junction: the outgoing edge alone."""


# The SWIG functions behind libsumo.vehicle.getPosition etc.: calling them directly skips a Python
# wrapper layer per call (measured: 3.8 us instead of 6.7 us to read 6 vehicles, ~3 % of a step).
_GETTERS = tuple(getattr(libsumo.libsumo._libsumo, f"vehicle_{name}", getattr(libsumo.vehicle, name))
                 for name in ("getPosition", "getAngle", "getSpeed", "getAcceleration"))


class Outcome(enum.Enum):
    """How an episode stands; everything but RUNNING ends it (TIMEOUT is a truncation)."""

    RUNNING = "running"
    SUCCESS = "success"
    COLLISION = "collision"
    VIOLATION = "violation"
    OFF_ROAD = "off_road"
    TIMEOUT = "timeout"
    SUMO_ERROR = "sumo_error"
    """SUMO failed inside the episode: logged, SUMO restarted, the episode truncated."""


class EpisodeOverError(WiseMoveError, RuntimeError):
    """Raised when `step` is called after the episode has ended, or before the first `reset`."""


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
        self.config = config or WorldConfig()
        self.intersection: Intersection = load_intersection(self.config.net_file, self.config.route_file)
        extra = {OUTGOING_ROUTE.format(r): (f.edges[1],) for r, f in self.intersection.routes.items()}
        self._session = SumoSession.join(self.config, extra)
        self._token = next(_world_tokens)
        self._parked: Snapshot | None = None
        self._scenarios = ScenarioBuilder(self.config, self.intersection)
        self._ego_route = self.intersection.routes[EGO_ROUTE]
        self.rng = np.random.default_rng()
        self.rules = MonitorBank(TRAFFIC_RULES, atoms=ATOMS)
        self._npc_routes: dict[str, str] = {}
        self.ego: BicycleState | None = None
        self.npc_states: dict[str, DiscreteState] = {}
        self.ego_state = DiscreteState()
        self.highest_priority = False
        self.npc_collisions = 0
        """NPC-NPC collisions SUMO reported this episode (a cross-check of the traffic model)."""
        self.held: frozenset[str] = frozenset()
        """NPCs held at their stop line because the ego has the right of way (see `right_of_way`)."""
        self.jerk = 0.0
        """Approximate jerk of the last step, (a - a_prev) / dt [m/s^3] (paper, section 2)."""
        self.step_count = 0
        self.outcome = Outcome.RUNNING
        self.violated_rule: str | None = None
        self._started = False
        self._closed = False
        self._atoms: dict[str, bool] = {}
        self._view: VehicleView | None = None
        self._others: list[VehicleView] = []
        self._other_flags: list[Flags] = []
        self._leader = None
        self._observation: np.ndarray | None = None
        self._observation_inputs: tuple | None = None  # built into `_observation` when first read

    # -- episode -----------------------------------------------------------------------------
    def reset(self, seed: int | None = None, scenario: Mapping[str, Any] | None = None) -> np.ndarray:
        """Starts an episode: placements from `scenario`, the rest drawn from the seeded RNG.

        Args:
            seed: reseeds the world's RNG; None continues its stream.
            scenario: exact placements (see `wisemove_sumo.world.scenario`).

        Raises:
            ScenarioError: a placement is impossible (overlap, off the network, unknown route,
                bad lane) or SUMO refuses to insert a vehicle there at that speed.
        """
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        ego, npcs = self._scenarios.build(scenario, self.rng)
        self._claim()
        while True:
            self._session.reset()
            refused = self._insert(ego, npcs)
            if not refused:
                break
            # A refused insertion leaves SUMO's insertion control stuck even across loadState
            # (SUMO 1.28): only a restart clears it. Refusals are rare (the generator keeps safe gaps).
            self._session.restart()
            if scenario is not None or EGO_ID in refused:
                name = "ego" if EGO_ID in refused else f"npc {refused[0][3:]}"
                raise ScenarioError(f"{name}: SUMO refused to insert it there at that speed (too close to another "
                                    "vehicle to brake in time); give it more room or less speed.")
            log.warning("SUMO refused to insert %s; the episode runs without them.", ", ".join(refused))
            npcs = [p for i, p in enumerate(npcs) if f"npc{i}" not in refused]
        self.step_count = 0
        self.outcome = Outcome.RUNNING
        self.violated_rule = None
        self.ego_state = DiscreteState()
        self.npc_states = {vid: DiscreteState() for vid in self._npc_routes}
        self.highest_priority = False
        self.held = frozenset()
        self.jerk = 0.0
        self.npc_collisions = 0
        self.rules.reset()
        self._started = True
        self._read_state()
        return self.observation

    def step(self, action: Sequence[float]) -> np.ndarray:
        """Advances the world by dt with ego control `action = (a, rho)` and returns the observation.

        Raises:
            EpisodeOverError: the episode has ended (see `outcome`); call `reset`.
        """
        self.advance(action)
        return self.observation

    def advance(self, action: Sequence[float]) -> None:
        """`step` without building the observation, for callers that read the world otherwise:
        options select their own features, and the observation is about a tenth of a step.
        `observation` still builds it on demand."""
        if not self._started or self.outcome is not Outcome.RUNNING:
            raise EpisodeOverError(f"The episode is over ({self.outcome.value}); call reset() before step().")
        a, rho = float(action[0]), float(action[1])
        if not (math.isfinite(a) and math.isfinite(rho)):
            raise ValueError(f"World.step: action must be finite, got {tuple(action)!r}.")
        if self._session.owner is not self:
            self._claim()
        cfg = self.config
        previous_accel = self.ego.a_prev
        self.ego = bicycle.step(self.ego, a, rho, cfg.dt, cfg.ego)
        self.jerk = (self.ego.a_prev - previous_accel) / cfg.dt
        x, y = bicycle.front_bumper(self.ego, cfg.ego)
        lane = self._ego_route.nearest_lane(self._ego_route.lateral(x, y))
        try:
            libsumo.vehicle.moveToXY(EGO_ID, "", lane, x, y, math.degrees(self.ego.theta), KEEP_ROUTE)
            libsumo.simulationStep()
            for vid in libsumo.simulation.getArrivedIDList():
                self._npc_routes.pop(vid, None)
                self.npc_states.pop(vid, None)
            if libsumo.simulation.getCollidingVehiclesNumber():
                self._log_npc_collisions()
        except SUMO_ERRORS as err:
            log.error("SUMO failed at step %d of the episode: %s; the episode is truncated and SUMO restarted.",
                      self.step_count, err)
            self._session.restart()
            self.outcome = Outcome.SUMO_ERROR
            return
        self.step_count += 1
        self._read_state()

    # -- reading the state -------------------------------------------------------------------
    def _views(self) -> tuple[VehicleView, list[VehicleView]]:
        length, width = self.config.ego.length, self.config.ego.width
        x, y = bicycle.front_bumper(self.ego, self.config.ego)
        ego = make_view(EGO_ID, self._ego_route, x, y, self.ego.theta, self.ego.v, self.ego.a_prev, length, width)
        get_position, get_angle, get_speed, get_accel = _GETTERS
        routes, radians = self.intersection.routes, math.radians
        others = []
        for vid, route in self._npc_routes.items():
            px, py = get_position(vid)
            others.append(make_view(vid, routes[route], px, py, radians(get_angle(vid)), get_speed(vid),
                                    get_accel(vid), length, width))
        return ego, others

    def _read_state(self) -> None:
        ego, others = self._views()
        intersection = self.intersection
        ego_flags = flags(ego, intersection)
        other_flags = [flags(o, intersection) for o in others]
        self.ego_state = self.ego_state.advance(ego_flags.in_stop_region, ego_flags.stopped)
        states = self.npc_states
        other_states = []
        for o, f in zip(others, other_flags):
            states[o.vid] = z = states[o.vid].advance(f.in_stop_region, f.stopped)
            other_states.append(z)
        self.highest_priority = self.highest_priority or has_priority_now(self.ego_state, ego_flags, other_states, other_flags)
        leader = find_leader(ego, others)
        atoms = ego_atoms(ego, self.ego_state, ego_flags, self.highest_priority, others, other_flags, leader, intersection)
        self._atoms = atoms
        self._view, self._others, self._other_flags = ego, others, other_flags
        self._leader = leader
        self._hold(npcs_to_hold(ego, atoms, others, other_flags))
        self._update_outcome(atoms)
        self._observation = None
        self._observation_inputs = (self.ego, ego, self.ego_state, atoms, others, other_states, self.config.dt)

    def _update_outcome(self, atoms: dict[str, bool]) -> None:
        verdicts = self.rules.step(self.rules.bits(atoms))
        if atoms["collision"]:
            self.outcome = Outcome.COLLISION
        elif Verdict.FALSE in verdicts:
            self.outcome = Outcome.VIOLATION
            self.violated_rule = self.rules.names[verdicts.index(Verdict.FALSE)]
        elif atoms["out_of_road"]:
            self.outcome = Outcome.OFF_ROAD
        elif atoms["in_goal_region"] and not atoms["over_speed_limit"]:
            self.outcome = Outcome.SUCCESS
        elif self.step_count * self.config.dt >= self.config.timeout - 1e-9:
            self.outcome = Outcome.TIMEOUT

    def _log_npc_collisions(self) -> None:
        """SUMO's own collision check, as a cross-check: NPC-NPC crashes are logged and counted
        (the ego's are decided by our oriented-box test)."""
        for c in libsumo.simulation.getCollisions():
            if EGO_ID not in (c.collider, c.victim):
                self.npc_collisions += 1
                log.warning("SUMO reports NPCs %s and %s colliding (%s) at step %d.", c.collider, c.victim,
                            c.type, self.step_count)

    def _hold(self, held: frozenset[str]) -> None:
        """Holds (speed 0) and releases (speed back to SUMO) NPCs as the right of way demands."""
        if held == self.held:
            return
        for vid in held - self.held:
            libsumo.vehicle.setSpeed(vid, 0.0)
        for vid in self.held - held:
            if vid in self._npc_routes:
                libsumo.vehicle.setSpeed(vid, -1.0)
        self.held = held

    # -- placing vehicles ----------------------------------------------------------------------
    def _insert(self, ego: Placement, npcs: list[Placement]) -> list[str]:
        """Adds the vehicles and lets SUMO insert them in one step; returns the ids SUMO refused.

        NPCs placed past the stop line are then moved onto the junction's internal lane or start
        on the outgoing edge alone; the ego is handed to the bicycle model.
        """
        vehicle = libsumo.vehicle
        routes = self.intersection.routes
        self._npc_routes = {}
        moves = []
        for vid, p, vtype in [(EGO_ID, ego, EGO_TYPE)] + [(f"npc{i}", p, NPC_TYPE) for i, p in enumerate(npcs)]:
            frame = routes[p.route]
            edge, pos = frame.lane_position(p.s)
            route_id = p.route
            if edge == frame.edges[1]:
                route_id = OUTGOING_ROUTE.format(p.route)
            speed = p.speed
            if edge == "":  # inside the junction: insert at the stop line at rest, then move in
                moves.append((vid, self.intersection.internal_lanes[(p.route, p.lane)], p.s, p.speed))
                pos, speed = frame.incoming_length, 0.0
            try:
                vehicle.add(vid, route_id, vtype, depart="now", departLane=str(p.lane),
                            departPos=repr(pos), departSpeed=repr(speed))
            except libsumo.TraCIException as err:
                raise ScenarioError(f"{p.name}: SUMO cannot insert it: {err}") from err
            if vid != EGO_ID:
                self._npc_routes[vid] = p.route
        libsumo.simulationStep()
        placed = set(vehicle.getIDList())
        refused = [vid for vid in [EGO_ID, *self._npc_routes] if vid not in placed]
        if refused:
            return refused
        for vid, lane_id, s, speed in moves:
            vehicle.moveTo(vid, lane_id, s)
            vehicle.setPreviousSpeed(vid, speed)
        for i, p in enumerate(npcs):
            vid = f"npc{i}"
            if vid in self._npc_routes:
                vehicle.setSpeedFactor(vid, p.speed_factor)
                vehicle.setTau(vid, p.tau)
                vehicle.setAccel(vid, p.accel)
        vehicle.setSpeedMode(EGO_ID, 0)
        vehicle.setLaneChangeMode(EGO_ID, 0)
        vehicle.setLength(EGO_ID, self.config.ego.length)
        vehicle.setWidth(EGO_ID, self.config.ego.width)
        frame = routes[ego.route]
        fx, fy = frame.point(ego.s, frame.lane_offsets[ego.lane] + ego.offset)
        self.ego = bicycle.from_front_bumper(fx, fy, frame.heading + ego.heading_error, ego.speed, self.config.ego)
        return []

    # -- snapshots ---------------------------------------------------------------------------
    def snapshot(self) -> Snapshot:
        """Saves the world (SUMO state at full precision plus the Python side) for `restore`."""
        self._claim()
        state = WorldState(
            started=self._started, ego=self.ego, jerk=self.jerk,
            npc_routes=tuple(self._npc_routes.items()), npc_states=tuple(self.npc_states.items()),
            ego_state=self.ego_state, highest_priority=self.highest_priority, held=self.held,
            npc_collisions=self.npc_collisions,
            step_count=self.step_count,
            outcome=self.outcome, violated_rule=self.violated_rule, rules=self.rules.copy(),
            rng_state=self.rng.bit_generator.state, atoms=self._atoms, view=self._view,
            others=tuple(self._others), other_flags=tuple(self._other_flags), leader=self._leader,
            observation=self.observation,
        )
        snap = Snapshot(self._token, self._session.directory, state)
        libsumo.simulation.saveState(str(snap.path))
        return snap

    def restore(self, snap: Snapshot) -> np.ndarray:
        """Puts the world back exactly as it was at `snapshot()`; returns that step's observation.

        The restored world is canonical: the same actions after the same restore give the same
        trajectory, bit for bit (SUMO's reload is exact for our deterministic traffic).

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
        self._session.load(snap.path)
        s = snap.state
        self._started, self.ego, self.jerk = s.started, s.ego, s.jerk
        self._npc_routes, self.npc_states = dict(s.npc_routes), dict(s.npc_states)
        self.ego_state, self.highest_priority, self.step_count = s.ego_state, s.highest_priority, s.step_count
        self.held, self.npc_collisions = s.held, s.npc_collisions
        self.outcome, self.violated_rule, self.rules = s.outcome, s.violated_rule, s.rules.copy()
        self.rng = np.random.default_rng()
        self.rng.bit_generator.state = s.rng_state
        self._atoms, self._view, self._others = s.atoms, s.view, list(s.others)
        self._other_flags, self._leader, self._observation = list(s.other_flags), s.leader, s.observation
        self._observation_inputs = None
        if self._started and EGO_ID in libsumo.vehicle.getIDList():
            # loadState resets these to SUMO's defaults (SUMO_NOTES). The ego is re-placed by the
            # moveToXY that precedes every simulationStep; calling it here would leave a pending
            # move that a later loadState turns into a dangling vehicle (a segfault in SUMO 1.28).
            libsumo.vehicle.setSpeedMode(EGO_ID, 0)
            libsumo.vehicle.setLaneChangeMode(EGO_ID, 0)
        for vid in self.held:  # speed overrides are not part of SUMO's saved state
            libsumo.vehicle.setSpeed(vid, 0.0)

    def park(self) -> None:
        """Called by the session before another world takes the simulation: keep ours aside."""
        if self._started and self._parked is None:
            self._parked = self.snapshot()

    def _claim(self) -> None:
        """Takes the simulation for this world, bringing back its parked state if it has one."""
        if self._closed:
            raise WiseMoveError("This World is closed; make a new one.")
        if self._session.acquire(self) and self._parked is not None:
            parked, self._parked = self._parked, None
            self._load(parked)
            parked.release()

    # -- public state ------------------------------------------------------------------------
    @property
    def atoms(self) -> dict[str, bool]:
        """The truth value of every atom of `predicates.ATOMS` at the current step."""
        return dict(self._atoms)

    @property
    def observation(self) -> np.ndarray:
        """The last observation (see `wisemove_sumo.world.observation` for the layout)."""
        if self._observation is None and self._observation_inputs is not None:
            self._observation = observation.observe(*self._observation_inputs)
        return self._observation

    @property
    def ego_view(self) -> VehicleView:
        """The ego in world and route coordinates."""
        return self._view

    @property
    def npc_views(self) -> list[VehicleView]:
        """Every NPC still on the network, in world and route coordinates."""
        return list(self._others)

    @property
    def leader(self) -> tuple[VehicleView, float] | None:
        """The vehicle ahead in the ego's lane (see `predicates.find_leader`) and the gap to it [m]."""
        if self._leader is None:
            return None
        return self._others[self._leader.index], self._leader.gap

    @property
    def npc_flags(self) -> list[Flags]:
        """Per-NPC stop-region / intersection / stopped facts, aligned with `npc_views`."""
        return list(self._other_flags)

    @property
    def time(self) -> float:
        """Simulated time since the episode began [s]."""
        return self.step_count * self.config.dt

    @property
    def terminated(self) -> bool:
        """The episode ended by success, collision, violation or leaving the road."""
        return self.outcome not in (Outcome.RUNNING, Outcome.TIMEOUT, Outcome.SUMO_ERROR)

    @property
    def truncated(self) -> bool:
        """The episode ran out of time."""
        return self.outcome in (Outcome.TIMEOUT, Outcome.SUMO_ERROR)

    def close(self) -> None:
        """Leaves the SUMO session (the last world to leave ends it); safe to call twice."""
        if self._parked is not None:
            self._parked.release()
            self._parked = None
        if not self._closed:
            self._closed = True
            self._session.leave(self)

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
