"""The option abstraction (paper, section 3.3): initiation, low-level policy, termination.

An option m = (initiation set, policy, termination). Here the initiation set is an LTL
precondition (Table 1) evaluated on the current state plus an optional state test; termination is
the disjunction of (i) a violated LTL requirement, (ii) the goal, (iii) collision (or another end
of the whole task) and (iv) a timeout. `OptionExecution` runs one option in a world and decides
that termination; the option training envs and the high-level env share it.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from typing import ClassVar

import numpy as np

from wisemove_sumo.options import features
from wisemove_sumo.rewards import weighted_norm
from wisemove_sumo.verifier import Monitor, MonitorBank, Verdict
from wisemove_sumo.world import ATOMS, Guard, Outcome, World
from wisemove_sumo.world.observation import heading_error


class Termination(enum.Enum):
    """Why an option ended. GOAL is its success; TIMEOUT a truncation; the rest failures."""

    GOAL = "goal"
    VIOLATION = "violation"
    """One of the option's additional LTL properties was violated."""
    PRECONDITION = "precondition"
    """Its precondition stopped holding before the goal was reached."""
    TRAFFIC_VIOLATION = "traffic_violation"
    """A traffic rule (phi1-phi3) was violated: the whole episode ends."""
    COLLISION = "collision"
    OFF_ROAD = "off_road"
    TIMEOUT = "timeout"

    @property
    def is_failure(self) -> bool:
        """True for the endings that earn the failure reward."""
        return self not in (Termination.GOAL, Termination.TIMEOUT)


class Option:
    """Base of the five manoeuvres. Subclasses set the class attributes and the hooks.

    Set these in every subclass: `name`, `features`, `max_steps`, `weights` and, where the paper
    gives one, `precondition`; `additional_properties` are the paper's Table 2 "additional LTL".
    """

    name: ClassVar[str]
    version: ClassVar[int] = 1
    """Bumped when the option's semantics change (its conditions, goal or requirements), so runs
    and results made with an older version never mix in (`semantics`)."""
    precondition: ClassVar[str | None] = None
    """LTL initiation condition (paper, Table 1); also a termination condition while running."""
    additional_properties: ClassVar[Mapping[str, str]] = {}
    """LTL requirements checked every step when `additional_ltl` is on (paper, Table 2)."""
    features: ClassVar[tuple[str, ...]]
    """Names from `options.features.FEATURES`: the policy's input."""
    max_steps: ClassVar[int]
    """Timeout, in steps of dt."""
    weights: ClassVar[Mapping[str, float]]
    """Weights of the squared errors of `errors` in the instantaneous cost (paper, eq. (4))."""
    goal_reward: ClassVar[float] = 10.0
    failure_reward: ClassVar[float] = -10.0
    cost_scale: ClassVar[float] = 0.1
    """The instantaneous reward is -cost_scale * weighted norm, so a whole option costs ~ the terminal rewards."""

    def __init__(self, additional_ltl: bool = True):
        features.check_names(self.features, type(self).__name__)
        self.additional_ltl = additional_ltl
        self._precondition = Monitor(self.precondition, atoms=ATOMS) if self.precondition else None
        properties = dict(self.additional_properties) if additional_ltl else {}
        if self.precondition:
            properties["precondition"] = self.precondition
        self._requirements = MonitorBank(properties, atoms=ATOMS) if properties else None

    # -- hooks -------------------------------------------------------------------------------
    def initiation_test(self, world: World) -> bool:
        """A state test beyond the LTL precondition (default: none)."""
        return True

    def goal_reached(self, world: World, run: OptionExecution) -> bool:
        """True once the option has done its job (`run` says since when and from where)."""
        raise NotImplementedError

    def errors(self, world: World, run: OptionExecution) -> dict[str, float]:
        """Continuous errors of the current state, the terms of the instantaneous cost."""
        raise NotImplementedError

    def initial_scenario(self, rng: np.random.Generator) -> dict:
        """A world scenario (see `world.scenario`) from this option's initial-state distribution."""
        raise NotImplementedError

    def hold(self, world: World, action: np.ndarray) -> np.ndarray:
        """The normalised `action` with the option's programmed hold applied, for the options-graph
        nodes that ask for it (`"hold": true`); an option without one (`has_hold`) returns it as it is."""
        return action

    @classmethod
    def has_hold(cls) -> bool:
        """The option overrides `hold`."""
        return cls.hold is not Option.hold

    # -- shared ------------------------------------------------------------------------------
    def available(self, world: World) -> bool:
        """The precondition does not fail on the current state and the state test passes."""
        if self._precondition is not None:
            self._precondition.reset()
            if self._precondition.step(world.atoms) is Verdict.FALSE:
                return False
        return self.initiation_test(world)

    def observe(self, world: World, run: OptionExecution) -> np.ndarray:
        """The policy's input: the selected, normalised features."""
        return features.select(world, self.features)

    @property
    def observation_size(self) -> int:
        """Length of `observe`'s vector."""
        return len(self.features)

    def reward(self, world: World, run: OptionExecution) -> float:
        """Minus the scaled weighted error norm, plus the terminal reward on the last step."""
        termination = run.termination
        reward = -self.cost_scale * weighted_norm(self.errors(world, run), self.weights)
        if termination is Termination.GOAL:
            reward += self.goal_reward
        elif termination is not None and termination.is_failure:
            reward += self.failure_reward
        return reward

    def standard_errors(self, world: World) -> dict[str, float]:
        """Lane-centre, heading, jerk and steering-rate errors, which most options penalise."""
        view = world.ego_view
        return {
            "lateral": view.lateral - view.route.lane_offsets[view.lane],
            "heading": heading_error(view.heading, view.route),
            "jerk": world.jerk,
            "steering_rate": world.ego.rho_prev,
            "steering": world.ego.psi,
        }


class OptionExecution:
    """One run of an option in a world: start it, step it with normalised actions, read why it ended.

    `guard` (the runtime shield, when one runs) sees every physical action before the world applies it.
    """

    def __init__(self, option: Option, world: World, guard: Guard | None = None):
        self.option = option
        self.world = world
        self.guard = guard
        self.steps = 0
        """Steps taken since the option started."""
        self.start_lane = world.ego_view.lane
        """The ego's lane when the option started."""
        self.termination: Termination | None = None
        self.violated: str | None = None
        """Name of the violated property or traffic rule, when there is one."""
        # The requirements read the states the option's own actions produce, from its first step:
        # the state it starts in is inherited (a standing start must not break "keep moving").
        self._requirements = option._requirements.copy() if option._requirements else None

    def act(self, action: np.ndarray) -> Termination | None:
        """Applies a normalised action in [-1, 1]^2 (through `guard`, if any) for one step; returns the
        termination, if any."""
        physical = self.world.config.ego.physical(action)
        self.world.advance(physical if self.guard is None else self.guard(physical))
        self.steps += 1
        self.termination = self._termination()
        return self.termination

    def _termination(self) -> Termination | None:
        world, option = self.world, self.option
        outcome = world.outcome
        if outcome is Outcome.COLLISION:
            return Termination.COLLISION
        if outcome is Outcome.VIOLATION:
            self.violated = world.violated_rule
            return Termination.TRAFFIC_VIOLATION
        if outcome is Outcome.OFF_ROAD:
            return Termination.OFF_ROAD
        if outcome is Outcome.SUCCESS or option.goal_reached(world, self):
            return Termination.GOAL
        if self._requirements is not None:
            verdicts = self._requirements.step(world.atoms)
            if Verdict.FALSE in verdicts:  # the scan in C; the name only when one failed
                self.violated = name = self._requirements.names[verdicts.index(Verdict.FALSE)]
                return Termination.PRECONDITION if name == "precondition" else Termination.VIOLATION
        if outcome is not Outcome.RUNNING or self.steps >= option.max_steps:
            return Termination.TIMEOUT
        return None
