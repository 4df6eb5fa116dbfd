"""Keeping the best policy a training saw, by validating it on fixed episodes as it learns."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from wisemove_sumo.provenance import write_json
from wisemove_sumo.world import WorldConfig, WorldMix

if TYPE_CHECKING:
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.callbacks import BaseCallback


class BestPolicyKeeper:
    """Validates the policy every `every` steps on fixed episodes and keeps the best one.

    DDPG's policy can collapse late in training (measured here: Stop validated 30/30 at 3x10^4
    steps and 1/30 at 7x10^4), so the run's model is the best validated policy, as SB3's
    EvalCallback keeps; validation seeds are disjoint from the test seeds. The validation curve
    goes into evaluation.json.
    """

    def __init__(
        self,
        option: str,
        every: int,
        episodes: int,
        seed: int,
        n_envs: int,
        run_dir: Path,
        world: WorldConfig | WorldMix | None,
    ):
        self.option, self.every, self.episodes, self.seed, self.n_envs = option, every, episodes, seed, n_envs
        self.run_dir, self.world = run_dir, world
        self.best_path = run_dir / "best_model.zip"
        self.curve: list[tuple[int, int]] = []
        previous = run_dir / "validation.json"
        if previous.exists():  # a resumed run continues its curve and its best
            self.curve = [(int(s), int(n)) for s, n in json.loads(previous.read_text())["curve"]]

    @property
    def best(self) -> tuple[int, int] | None:
        """(steps, successes) of the best validation so far (later wins ties)."""
        return max(self.curve, key=lambda p: (p[1], p[0])) if self.curve else None

    def callback(self) -> BaseCallback:
        """The SB3 callback that validates every `every` steps."""
        from stable_baselines3.common.callbacks import BaseCallback

        keeper = self

        class Validate(BaseCallback):
            def _on_step(self) -> bool:
                if self.num_timesteps % keeper.every < keeper.n_envs:
                    keeper.validate(self.model, self.num_timesteps)
                return True

        return Validate()

    def validate(self, model: BaseAlgorithm, steps: int) -> None:
        """Runs the validation episodes and keeps the model if it is the best so far."""
        from wisemove_sumo.backends import LearnedController
        from wisemove_sumo.evaluation import evaluate_option
        from wisemove_sumo.options.option_env import OptionEnv
        from wisemove_sumo.training.runs import save_model_atomic

        env = OptionEnv(option=self.option, additional_ltl=True, config=self.world)
        try:
            result = evaluate_option(env, LearnedController(model), self.episodes, self.seed)
        finally:
            env.close()
        improved = self.best is None or result.success >= self.best[1]
        self.curve.append((steps, result.success))
        if improved:
            save_model_atomic(model, self.best_path)
        write_json(self.run_dir / "validation.json", {"curve": self.curve, "episodes": self.episodes})
        model.logger.record("validation/success", result.success)

    def install_best(self) -> None:
        """Makes the best validated policy the run's model.zip (if there was a validation)."""
        if self.best_path.exists():
            self.best_path.replace(self.run_dir / "model.zip")
