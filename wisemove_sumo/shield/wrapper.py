"""`ShieldWrapper`: any controller of `Intersection-v0` or `Option-v0` runs shielded (an SB3 policy too)."""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.shield.core import ShieldConfig, ShieldDecision
from wisemove_sumo.shield.factory import OURS, make_shield
from wisemove_sumo.world import World


class ShieldWrapper(gym.Wrapper[Any, Any, Any, Any]):
    """Puts a shield of `kind` (`shield.SHIELD_KINDS`, ours by default) between the agent's action
    and the wrapped env's world.

    The action space stays the env's own (physical for `Intersection-v0`, normalised [-1, 1]^2 for
    `Option-v0`): the shield is the env's `guard`, which sees the physical (a, rho) the env would
    apply and returns the one to apply, so a fallback reaches the world in its own units.

    `info` gains `shield_intervened` (this step), `shield_reasons` (the failed checks),
    `shield_lookahead` (the step needed the SUMO lookahead), `shield_interventions` (this episode
    so far) and `shield_action` (the (a [m/s^2], rho [rad/s]) applied).
    """

    def __init__(self, env: gym.Env, config: ShieldConfig | None = None, kind: str = OURS):
        super().__init__(env)
        base = env.unwrapped
        world = getattr(base, "world", None)
        if not isinstance(world, World) or not hasattr(base, "guard"):
            raise ConfigError(
                f"ShieldWrapper: {type(base).__name__} has no `world` (a wisemove_sumo World) and `guard`; "
                "wrap Intersection-v0 or Option-v0."
            )
        self.shield = make_shield(kind, world, config)
        base.guard = self.shield.apply

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self.shield.reset(self.env.unwrapped.world)  # type: ignore[attr-defined]  # a mix's episode world
        return obs, {**info, "shield_interventions": 0}

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        decision = self.shield.last
        assert decision is not None  # the env's step went through the guard
        return obs, reward, terminated, truncated, {**info, **self._info(decision)}

    def _info(self, decision: ShieldDecision) -> dict[str, Any]:
        return {
            "shield_intervened": decision.intervened,
            "shield_reasons": list(decision.reasons),
            "shield_lookahead": decision.lookahead,
            "shield_interventions": self.shield.episode_interventions,
            "shield_action": decision.action,
        }
