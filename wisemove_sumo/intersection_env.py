"""`wisemove_sumo/Intersection-v0`: the whole task with continuous ego control, as a gymnasium env."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.rewards import TerminalRewards, weighted_norm
from wisemove_sumo.world import Guard, Outcome, World, WorldConfig, observation
from wisemove_sumo.world.render import WorldRendering
from wisemove_sumo.world.scenarios import Scenario, scenario_config


@dataclass(frozen=True)
class IntersectionReward:
    """Weights of the instantaneous cost (squared errors) and the terminal rewards (paper, eq. (4))."""

    speed: float = 0.01
    """On (v - speed limit) [m/s]."""
    lateral: float = 0.1
    """On the offset from the lane centre [m]."""
    heading: float = 1.0
    """On the heading error [rad]."""
    jerk: float = 0.001
    """On (a - a_prev) / dt [m/s^3]."""
    steering_rate: float = 0.1
    """On rho [rad/s]."""
    terminal: TerminalRewards = field(default_factory=TerminalRewards)


class IntersectionEnv(WorldRendering, gym.Env[np.ndarray, np.ndarray]):
    """Drive the ego from its start on the horizontal route through the all-way stop to the goal.

    ## Action Space
    `Box([-a_max, -rho_max], [a_max, rho_max])`: acceleration [m/s^2] and steering rate [rad/s].

    ## Observation Space
    `Box(-inf, inf, (observation.SIZE,), float32)`, the layout of `wisemove_sumo.world.observation`.

    ## Rewards
    Each step: minus the weighted Euclidean norm of the speed, lateral, heading, jerk and steering
    errors (`IntersectionReward`); at the end: success +200, violation, collision or leaving the
    road -200.

    ## Starting State
    Ego 25-60 m before the stop line in a random lane at a random speed; 0-6 aggressive NPCs
    (`WorldConfig`), or the start and the traffic of a named scenario (`scenario="dense"`, see
    `wisemove_sumo.world.scenarios`). `reset(options={"scenario": {...}})` places vehicles exactly.

    ## Episode End
    * Termination: success (front past x = 60 at or below the limit), collision, violation of a
      traffic rule (phi1-phi3, checked by the incremental verifier), leaving the road.
    * Truncation: 60 s of simulated time, or a SUMO failure (logged; SUMO restarts).
    `info["outcome"]` names the end, `info["violated_rule"]` the rule.

    ## Arguments
    `config`: a `WorldConfig` or a mapping of its fields; `scenario`: instead of `config`, a scenario
    of the suite by name (`paper`, `dense`, `mixed`, `reckless`, `rush`), a scenario file's path or a
    `Scenario`; `reward`: an `IntersectionReward` or a mapping; `render_mode`: `"rgb_array"` or None.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012  (gym.Env declares it a plain dict)
    guard: Guard | None = None
    """Sees every action before the world applies it (`shield.ShieldWrapper` sets it)."""

    def __init__(
        self,
        config: WorldConfig | dict | None = None,
        reward: IntersectionReward | dict | None = None,
        render_mode: str | None = None,
        scenario: str | Path | Scenario | None = None,
    ):
        if isinstance(config, dict):
            config = from_mapping(WorldConfig, config)
        config = scenario_config(config, scenario)
        if isinstance(reward, dict):
            reward = from_mapping(IntersectionReward, reward)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ConfigError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}."
            )
        self.world = World(config)
        self.reward_weights = reward or IntersectionReward()
        self.render_mode = render_mode
        ego = self.world.config.ego
        self.action_space = gym.spaces.Box(
            np.array([-ego.a_max, -ego.rho_max], dtype=np.float32), np.array([ego.a_max, ego.rho_max], dtype=np.float32)
        )
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (observation.SIZE,), np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        scenario = (options or {}).get("scenario")
        obs = self.world.reset(seed=seed, scenario=scenario)
        return obs, self._info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        guard = self.guard
        obs = self.world.step(action if guard is None else guard((float(action[0]), float(action[1]))))
        return obs, self._reward(), self.world.terminated, self.world.truncated, self._info()

    def _reward(self) -> float:
        world, w = self.world, self.reward_weights
        ego, view = world.ego, world.ego_view
        errors = {
            "speed": ego.v - world.intersection.speed_limit,
            "lateral": view.lateral - view.route.lane_offsets[view.lane],
            "heading": observation.heading_error(view.heading, view.route),
            "jerk": world.jerk,
            "steering_rate": ego.rho_prev,
        }
        weights = {
            "speed": w.speed,
            "lateral": w.lateral,
            "heading": w.heading,
            "jerk": w.jerk,
            "steering_rate": w.steering_rate,
        }
        reward = -weighted_norm(errors, weights)
        terminal = {
            Outcome.SUCCESS: w.terminal.success,
            Outcome.VIOLATION: w.terminal.violation,
            Outcome.COLLISION: w.terminal.collision,
            Outcome.OFF_ROAD: w.terminal.off_road,
        }
        return reward + terminal.get(world.outcome, 0.0)

    def _info(self) -> dict[str, Any]:
        return {"outcome": self.world.outcome.value, "violated_rule": self.world.violated_rule, "time": self.world.time}
