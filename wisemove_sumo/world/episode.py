"""The Python side of one episode: everything of a world's state that SUMO does not hold.

`World` keeps one `EpisodeState`: a new one on every reset, a copy of it in every snapshot, and a
copy of that put back on every restore. Whatever is added to an episode's state goes here, and
snapshots and restores carry it without further code.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass, field

import numpy as np

from wisemove_sumo.errors import EpisodeOverError
from wisemove_sumo.verifier import MonitorBank
from wisemove_sumo.world.bicycle import BicycleState
from wisemove_sumo.world.observation import ObservationInputs
from wisemove_sumo.world.predicates import Flags, Leader
from wisemove_sumo.world.scenario import Driver
from wisemove_sumo.world.vehicles import DiscreteState, VehicleView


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


@dataclass(eq=False)
class EpisodeState:
    """One episode's Python-side state (see module docstring); `copy()` gives an independent twin.

    Containers that a step changes in place (`npc_routes`, `npc_states`, `npc_profiles`, `rules`) are copied by
    `copy()`. The per-step readings (`atoms`, `view`, `others`, `other_flags`, `leader`,
    `observation`, `observation_inputs`) are replaced by every step, never changed in place, so a
    copy shares them.
    """

    rules: MonitorBank
    """The traffic-rule monitors, stepped with the atoms of every step."""
    started: bool = False
    """A reset has placed the vehicles (False only before a world's first reset)."""
    ego: BicycleState | None = None
    """The ego's continuous state (bicycle model)."""
    jerk: float = 0.0
    """Approximate jerk of the last step, (a - a_prev) / dt [m/s^3] (paper, section 2)."""
    npc_routes: dict[str, str] = field(default_factory=dict)
    """Route id of every NPC still on the network, by vehicle id (SUMO's insertion order)."""
    npc_states: dict[str, DiscreteState] = field(default_factory=dict)
    """Discrete state of every NPC still on the network."""
    npc_profiles: dict[str, str] = field(default_factory=dict)
    """Driver profile name of every NPC still on the network (`WorldConfig.profile`)."""
    defiant: frozenset[str] = frozenset()
    """NPCs (ever placed this episode) whose profile does not yield to the ego (never held)."""
    next_arrival: tuple[float, ...] = ()
    """Time of the next arrival per lane of `WorldConfig.arrivals` [s] (inf for a zero rate)."""
    arrival_queues: tuple[tuple[Driver, ...], ...] = ()
    """Due arrivals per lane of `WorldConfig.arrivals`, oldest first, waiting for their lane's entry to clear."""
    arrival_count: int = 0
    """Arrivals inserted so far: the next one is `arr<arrival_count>`."""
    ego_state: DiscreteState = DiscreteState()  # noqa: RUF009 (an immutable NamedTuple)
    highest_priority: bool = False
    """The ego's right of way, latched once gained (see `predicates.ego_atoms`)."""
    held: frozenset[str] = frozenset()
    """NPCs held at their stop line because the ego has the right of way (see `right_of_way`)."""
    npc_collisions: int = 0
    """NPC-NPC collisions SUMO reported this episode (a cross-check of the traffic model)."""
    step_count: int = 0
    outcome: Outcome = Outcome.RUNNING
    violated_rule: str | None = None
    """Name of the rule whose violation ended the episode (outcome VIOLATION), else None."""
    violated_property: str | None = None
    """The monitored property that broke (the rule, or its part: `traffic_rules`), else None."""
    atoms: dict[str, bool] = field(default_factory=dict)
    view: VehicleView | None = None
    """The ego's view at the current step."""
    others: list[VehicleView] = field(default_factory=list)
    """Every NPC's view at the current step, in `npc_routes` order."""
    other_flags: list[Flags] = field(default_factory=list)
    """Aligned with `others`."""
    leader: Leader | None = None
    observation: np.ndarray | None = None
    """The observation vector, once built from `observation_inputs` (it is built on first read)."""
    observation_inputs: ObservationInputs | None = None

    def require_ego(self) -> BicycleState:
        """`ego`, which a reset has placed.

        Raises:
            EpisodeOverError: before the first reset (there is no ego yet).
        """
        ego = self.ego
        if ego is None:
            raise EpisodeOverError("There is no episode yet; call reset() first.")
        return ego

    def require_view(self) -> VehicleView:
        """`view`, which every reset and step reads.

        Raises:
            EpisodeOverError: before the first reset (there is no ego yet).
        """
        view = self.view
        if view is None:
            raise EpisodeOverError("There is no episode yet; call reset() first.")
        return view

    def copy(self) -> EpisodeState:
        """An independent twin: what a step changes in place is copied, the rest shared."""
        return dataclasses.replace(
            self,
            rules=self.rules.copy(),
            npc_routes=dict(self.npc_routes),
            npc_states=dict(self.npc_states),
            npc_profiles=dict(self.npc_profiles),
        )
