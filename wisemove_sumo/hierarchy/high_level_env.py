"""`wisemove_sumo/HighLevel-v0`: choose the next option; each step runs it to its termination.

The high-level POMDP of the paper (section 3.3): the action is an option (a node of the options
graph), executed with its low-level policy in the full task until it terminates; the reward
comes from the full task. Only available options may be chosen: the availability mask is the
last `n_options` entries of the observation (and `info["action_mask"]`). A masked option is never
run: choosing one is a no-op with reward INVALID_REWARD and `info["invalid_action"]`, and
INVALID_STREAK such choices in a row truncate the episode (a masked policy,
`backends.masked_dqn.MaskedDQN`, never makes one).
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from wisemove_sumo.backends import Controller, controller_for
from wisemove_sumo.errors import ConfigError
from wisemove_sumo.hierarchy.graph import OptionsGraph, load_graph
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.options import features as option_features
from wisemove_sumo.options import option_class
from wisemove_sumo.options.base import Option, OptionExecution
from wisemove_sumo.resources import DEFAULT_GRAPH
from wisemove_sumo.shield import Shield, ShieldConfig, make_shield
from wisemove_sumo.shield.factory import OURS, ShieldChoice, shield_kind
from wisemove_sumo.world import ATOMS, Outcome, World, WorldConfig, WorldMix
from wisemove_sumo.world.general_observation import SIZE as GENERAL_SIZE
from wisemove_sumo.world.general_observer import GeneralObserver
from wisemove_sumo.world.mix import draw_world, open_worlds
from wisemove_sumo.world.observation import MAX_VEHICLES, nearest_first
from wisemove_sumo.world.scenarios import Scenario, scenario_config
from wisemove_sumo.world.snapshot import Snapshot

SITUATION = (
    "v",
    "psi",
    "lane_offset",
    "heading_error",
    "to_stop_line",
    "to_junction_exit",
    "leader_gap",
    "leader_speed",
)
"""Normalised ego features at the head of the high-level observation."""
TERMINAL = {Outcome.SUCCESS: 10.0, Outcome.VIOLATION: -10.0, Outcome.COLLISION: -10.0, Outcome.OFF_ROAD: -10.0}
"""Full-task terminal rewards of a decision that ends the episode."""
Act = Callable[[np.ndarray, World], np.ndarray]
"""A controller's `act`: the option's features and the world in, a normalised action out."""
PROGRESS_REWARD = 1.0
"""Per 100 m driven along the route."""
TIME_COST = 0.01
"""Per second of simulated time."""
INVALID_REWARD = -1.0
"""Reward of choosing a masked option (nothing runs)."""
INVALID_STREAK = 10
"""Masked choices in a row that truncate the episode."""


class HighLevelEnv(gym.Env[np.ndarray, np.int64]):
    """Choose options for the whole task.

    ## Action Space
    `Discrete(n_options)`: the index of a node of the options graph (`graph.aliases`).

    ## Observation Space
    `Box`: normalised ego features (`SITUATION`), the 20 atoms, the nearest 6 vehicles
    (present, dx, dy in 40 m, speed of the limit, waited in 10 s, on the crossing route, s in 40 m),
    a one-hot of the option that ran last, and the availability mask of the options. A graph whose
    `observation` is `general` has the junction-general observation (`world.general_observation`,
    164 entries in [-1, 1]) in place of the first three parts.

    ## Rewards
    +1 per 100 m of progress along the route, -0.01 per simulated second; when the episode ends:
    success +10, violation, collision or leaving the road -10.

    ## Episode End
    * Termination: the full task ends (success, violation, collision, off-road).
    * Truncation: the world's timeout, no option is available (`info["dead_end"]`), or
      INVALID_STREAK masked choices in a row (`info["invalid_action"]`; they are not run).

    ## Arguments
    `graph`: a packaged graph's name (`default`, `suite`, `manual`), an options-graph JSON path or an
    `OptionsGraph`; `config`: a `WorldConfig` or mapping, or a `WorldMix` (each episode in one of its
    worlds, drawn with the env's generator); `scenario`: instead of `config`, a scenario's name, file
    path or `Scenario` (as `Intersection-v0` and `Option-v0` take it);
    `shield`: run every world step of every option through a runtime shield (`wisemove_sumo.shield`):
    True or "ours" (ours), "rss" (RSS, docs/rss.md), a `ShieldConfig` (ours with those margins),
    False, or None for the graph's `"shield"` field. Shielded, `info` has `shield_interventions`
    (this option run's).

    ## Imagined steps
    A planner looks ahead in the same env: `snapshot()`/`restore()` save and put back the episode
    (the world and the env's own state, the last option and the masked-choice streak), and steps
    inside `with env.imagined():` are not the episode's: `on_world_step` is not called for them
    and the shield does not count them, so what both report is the executed steps, whoever plans.
    """

    metadata = {"render_modes": []}  # noqa: RUF012  (gym.Env declares it a plain dict)

    def __init__(
        self,
        graph: str | Path | OptionsGraph = DEFAULT_GRAPH,
        config: WorldConfig | WorldMix | dict | None = None,
        world: World | None = None,
        shield: ShieldChoice | ShieldConfig | None = None,
        scenario: str | Path | Scenario | None = None,
    ):
        if isinstance(config, dict):
            config = from_mapping(WorldConfig, config)
        self.graph = load_graph(graph) if not isinstance(graph, OptionsGraph) else graph
        self.worlds: tuple[World, ...] = ()
        """Every world of a `WorldMix` config (empty otherwise); `world` is the episode's."""
        if isinstance(config, WorldMix):
            self.worlds = open_worlds(config, world=world, scenario=scenario)
            self.world = self.worlds[0]
        elif world is not None and scenario is not None:
            raise ConfigError("Pass a world or a scenario, not both: the world already has its configuration.")
        else:
            self.world = world or World(scenario_config(config, scenario))
        self._owns_world = world is None
        self.options: list[Option] = [
            option_class(n.option)(additional_ltl=n.additional_ltl) for n in self.graph.nodes.values()
        ]
        self.controllers: list[Controller] = [controller_for(n.option, n.policy) for n in self.graph.nodes.values()]
        n = len(self.options)
        head = GENERAL_SIZE if self.graph.observation == "general" else len(SITUATION) + len(ATOMS) + 7 * MAX_VEHICLES
        size = head + 2 * n
        self._observers: dict[int, GeneralObserver] = {}
        """The junction-general observer of each world (by id), for a graph whose observation is `general`."""
        self.action_space = gym.spaces.Discrete(n)
        self.observation_space = gym.spaces.Box(-10.0, 10.0, (size,), np.float32)
        self.last: int | None = None
        """Index of the option that ran last (None before the first decision)."""
        self._invalid_streak = 0
        self.on_world_step: Callable[[str, bool], None] | None = None
        """Called after every executed world step (not the imagined ones) with the running option's
        alias and whether the shield replaced its action (for metrics and recording)."""
        if shield is None:
            shield = self.graph.shield
        kind = OURS if isinstance(shield, ShieldConfig) else shield_kind(shield)
        self.shield: Shield | None = (
            make_shield(kind, self.world, shield if isinstance(shield, ShieldConfig) else None) if kind else None
        )
        """The runtime shield every world step of every option goes through (None: unshielded)."""

    # -- observation and mask ------------------------------------------------------------------
    def action_mask(self) -> np.ndarray:
        """True for the options that may run now: available, and allowed to follow the last one."""
        allowed = set(self.graph.successors(None if self.last is None else self.graph.aliases[self.last]))
        running = self.world.outcome is Outcome.RUNNING
        return np.array(
            [
                running and alias in allowed and option.available(self.world)
                for alias, option in zip(self.graph.aliases, self.options, strict=True)
            ],
            dtype=bool,
        )

    def _paper_situation(self) -> np.ndarray:
        """The paper's observation head: `SITUATION`, the atoms, the nearest `MAX_VEHICLES` vehicles."""
        world = self.world
        values = list(option_features.select(world, SITUATION))
        atoms = world.atoms
        values += [float(atoms[a]) for a in ATOMS]
        ego = world.ego_view
        limit = world.intersection.speed_limit
        others = world.npc_views
        for view in (others[i] for i in nearest_first(ego, others, MAX_VEHICLES)):
            waited = max(world.npc_states[view.vid].waited, 0) * world.config.dt
            values += [
                1.0,
                (ego.x - view.x) / 40.0,
                (ego.y - view.y) / 40.0,
                view.speed / limit,
                waited / 10.0,
                float(view.route is not ego.route),
                view.s / 40.0,
            ]
        values += [0.0] * (7 * (MAX_VEHICLES - min(len(others), MAX_VEHICLES)))
        return np.asarray(values, dtype=np.float32)

    def _general_situation(self) -> np.ndarray:
        """The junction-general observation of the episode's world (its observer made at its first use)."""
        observer = self._observers.get(id(self.world))
        if observer is None:
            observer = self._observers[id(self.world)] = GeneralObserver(self.world)
        return observer.observe()

    def _observation(self, mask: np.ndarray) -> np.ndarray:
        head = self._general_situation() if self.graph.observation == "general" else self._paper_situation()
        last = np.zeros(len(self.options))
        if self.last is not None:
            last[self.last] = 1.0
        obs = np.concatenate([head, last.astype(np.float32), mask.astype(np.float32)])
        return np.clip(obs, -10.0, 10.0)

    # -- gym API -------------------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if self.worlds:  # a mix: this episode's world first (a single world draws nothing here)
            self.world = draw_world(self.worlds, self.np_random)
        scenario = (options or {}).get("scenario")
        self.world.reset(seed=seed if seed is not None else int(self.np_random.integers(2**31)), scenario=scenario)
        self.last = None
        self._invalid_streak = 0
        if self.shield is not None:
            self.shield.reset(self.world)
        mask = self.action_mask()
        return self._observation(mask), {"action_mask": mask}

    def step(self, action: int | np.integer) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        reward, terminated, truncated, info = self.run_option(action)
        return self._observation(info["action_mask"]), reward, terminated, truncated, info

    def run_option(self, action: int | np.integer) -> tuple[float, bool, bool, dict[str, Any]]:
        """`step` without building the observation: (reward, terminated, truncated, info).

        For callers that read only the outcome, as the planner's rollouts do after their last decision.
        """
        index = int(action)
        mask = self.action_mask()
        if not mask[index]:
            self._invalid_streak += 1
            info = {
                "action_mask": mask,
                "option": self.graph.aliases[index],
                "invalid_action": True,
                "termination": None,
                "violated": None,
                "outcome": self.world.outcome.value,
                "violated_rule": None,
                "steps": 0,
                "dead_end": False,
                **({"shield_interventions": 0} if self.shield is not None else {}),
            }
            return INVALID_REWARD, False, self._invalid_streak >= INVALID_STREAK, info
        self._invalid_streak = 0
        world = self.world
        s0, t0 = world.ego_view.s, world.time
        run, interventions = self._execute(index)
        self.last = index
        reward = PROGRESS_REWARD * (world.ego_view.s - s0) / 100.0 - TIME_COST * (world.time - t0)
        reward += TERMINAL.get(world.outcome, 0.0)
        mask = self.action_mask()
        dead_end = world.outcome is Outcome.RUNNING and not mask.any()
        assert run.termination is not None  # _execute runs the option until it terminates
        info = {
            "action_mask": mask,
            "option": self.graph.aliases[index],
            "termination": run.termination.value,
            "violated": run.violated,
            "outcome": world.outcome.value,
            "violated_rule": world.violated_rule,
            "steps": run.steps,
            "dead_end": dead_end,
            "invalid_action": False,
        }
        if self.shield is not None:
            info["shield_interventions"] = interventions
        return float(reward), world.terminated, world.truncated or dead_end, info

    def _execute(self, index: int) -> tuple[OptionExecution, int]:
        """Runs option `index` with its controller (through the shield, if any) until it terminates
        (the inner loop of every step); returns the run and the shield's interventions in it."""
        world = self.world
        option = self.options[index]
        act: Act = self.controllers[index].act
        shield = self.shield
        run = OptionExecution(option, world, shield.apply if shield is not None else None)
        alias = self.graph.aliases[index]
        if self.graph.nodes[alias].hold:
            act = _with_hold(option, act)
        observe, step = option.observe, run.act
        hook = None if world.imagining else self.on_world_step
        interventions = 0
        while run.termination is None:
            step(act(observe(world, run), world))
            shielded = shield is not None and shield.last is not None and shield.last.intervened
            interventions += shielded
            if hook is not None:
                hook(alias, shielded)
        return run, interventions

    # -- imagined steps ------------------------------------------------------------------------
    def snapshot(self) -> HighLevelSnapshot:
        """Saves the episode (the world and the env's own state) for `restore`."""
        memory = self.shield.memory() if self.shield is not None else None
        return HighLevelSnapshot(self.world.snapshot(), self.last, self._invalid_streak, memory)

    def restore(self, snap: HighLevelSnapshot) -> None:
        """Puts the episode back exactly as it was at `snapshot()` (of this env, in this episode's world)."""
        self.world.restore(snap.world)
        self.last = snap.last
        self._invalid_streak = snap.invalid_streak
        if self.shield is not None:
            self.shield.recall(snap.shield_memory)

    def imagined(self) -> AbstractContextManager[None]:
        """Marks the steps inside as imagined (see the class docstring): `World.imagined` of the episode's world."""
        return self.world.imagined()

    def close(self) -> None:
        if self._owns_world:
            for world in self.worlds or (self.world,):
                world.close()
        super().close()


@dataclass(frozen=True)
class HighLevelSnapshot:
    """A saved `HighLevelEnv` episode: restore it with `HighLevelEnv.restore` as often as needed."""

    world: Snapshot
    last: int | None
    """The env's `last` (the option that ran last), which the mask and the manual rules read."""
    invalid_streak: int
    shield_memory: object = None
    """What the shield remembers across steps (`Shield.memory`; RSS's constellations), None without one."""

    def release(self) -> None:
        """Deletes the world's state file; the snapshot cannot be restored afterwards."""
        self.world.release()


def _with_hold(option: Option, act: Act) -> Act:
    """`act` followed by the option's programmed hold (a graph node's `"hold": true`)."""

    def held(features: np.ndarray, world: World) -> np.ndarray:
        return option.hold(world, act(features, world))

    return held
