"""`wisemove_sumo/Option-v0`: one option's training environment, in the full SUMO world."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from wisemove_sumo.errors import EpisodeOverError, ScenarioError, WiseMoveError
from wisemove_sumo.json_config import from_mapping
from wisemove_sumo.options import option_class
from wisemove_sumo.options.base import OptionExecution, Termination
from wisemove_sumo.world import Guard, Outcome, World, WorldConfig, WorldMix
from wisemove_sumo.world.mix import draw_world, open_worlds
from wisemove_sumo.world.render import WorldRendering
from wisemove_sumo.world.scenarios import Scenario, scenario_config

FEATURE_BOUND = 10.0
"""Features are clipped to +-this (they are normalised to about +-1; the bound only guards outliers)."""
RESAMPLE_ATTEMPTS = 100
"""Initial states drawn per reset until the option's initiation condition holds."""


class OptionEnv(WorldRendering, gym.Env[np.ndarray, np.ndarray]):
    """Train one option's low-level policy (paper, section 3.3).

    ## Action Space
    `Box(-1, 1, (2,))`: acceleration / a_max and steering rate / rho_max.

    ## Observation Space
    The option's selected, normalised features (`Option.features`), clipped to +-10.

    ## Rewards
    Each step minus the option's scaled, weighted error norm; +10 on its goal, -10 on a failure
    (violated requirement, lost precondition, traffic violation, collision, leaving the road).

    ## Starting State
    The option's own initial-state distribution (`Option.initial_scenario`), redrawn until the
    option's initiation condition holds (Stop: approaching the stop region; Wait: stopped in the
    stop region with traffic at the other approach; Follow: a leader ahead; ChangeLane: away from
    the junction; KeepLane: anywhere on a lane).

    ## Episode End
    * Termination: the option's goal, or a failure (`info["termination"]`, `info["violated"]`).
    * Truncation: the option's timeout or the world's.

    ## Arguments
    `option`: KeepLane, Stop, Wait, Follow or ChangeLane; `additional_ltl`: check the option's
    additional LTL properties (paper, Table 2); `config`: a `WorldConfig` or a mapping of it, or a
    `WorldMix` (each episode in one of its worlds, drawn with the env's generator); `scenario`:
    instead of `config`, a scenario's name, file path or `Scenario` (its traffic runs around the
    option's own initial states).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012  (gym.Env declares it a plain dict)
    guard: Guard | None = None
    """Sees every physical action before the world applies it (`shield.ShieldWrapper` sets it)."""

    def __init__(
        self,
        option: str = "Stop",
        additional_ltl: bool = True,
        config: WorldConfig | WorldMix | dict | None = None,
        render_mode: str | None = None,
        scenario: str | Path | Scenario | None = None,
    ):
        if isinstance(config, dict):
            config = from_mapping(WorldConfig, config)
        self.option = option_class(option)(additional_ltl=additional_ltl)
        if isinstance(config, WorldMix):
            self.worlds = open_worlds(config, scenario=scenario)
            self.world = self.worlds[0]
        else:
            self.world = World(scenario_config(config, scenario))
        self.render_mode = render_mode
        self.action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.observation_space = gym.spaces.Box(
            -FEATURE_BOUND, FEATURE_BOUND, (self.option.observation_size,), np.float32
        )
        self.run: OptionExecution | None = None

    def _execution(self) -> OptionExecution:
        """`run`, which `reset` starts.

        Raises:
            EpisodeOverError: before the first reset.
        """
        if self.run is None:
            raise EpisodeOverError("The option has not started; call reset() before step().")
        return self.run

    def _observation(self) -> np.ndarray:
        return np.clip(self.option.observe(self.world, self._execution()), -FEATURE_BOUND, FEATURE_BOUND)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if self.worlds:  # a mix: this episode's world first (a single world draws nothing here)
            self.world = draw_world(self.worlds, self.np_random)
        for _ in range(RESAMPLE_ATTEMPTS):
            given = (options or {}).get("scenario")
            scenario = given or self.option.initial_scenario(self.np_random)
            try:
                self.world.reset(seed=int(self.np_random.integers(2**31)), scenario=scenario)
            except ScenarioError:
                if given:
                    raise
                continue  # a random draw SUMO cannot insert (too close at that speed): draw again
            if self.world.outcome is Outcome.RUNNING and self.option.available(self.world):
                break
            if options and options.get("scenario"):
                raise WiseMoveError(f"{self.option.name} is not available in the given scenario.")
        else:
            raise WiseMoveError(
                f"{self.option.name}: no initial state out of {RESAMPLE_ATTEMPTS} met its precondition."
            )
        self.run = OptionExecution(self.option, self.world, self.guard)
        return self._observation(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        run = self._execution()
        termination = run.act(action)
        reward = self.option.reward(self.world, run)
        info = {"termination": termination.value if termination else None, "violated": run.violated}
        terminated = termination is not None and termination is not Termination.TIMEOUT
        truncated = termination is Termination.TIMEOUT
        return self._observation(), float(reward), terminated, truncated, info
