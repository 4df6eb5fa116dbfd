"""Policy inference: the numpy forward passes against SB3's, on the shipped models, in the same run."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import TYPE_CHECKING, cast

import gymnasium as gym
import numpy as np

from wisemove_sumo.backends import LearnedController
from wisemove_sumo.benchmarks.counts import at_least
from wisemove_sumo.benchmarks.timing import per_call
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.resources import MODELS_DIR

if TYPE_CHECKING:
    from wisemove_sumo.world import World


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--calls", type=at_least(1), default=2000, help="calls per timed batch (default 2000)")


def run(args: argparse.Namespace) -> dict[str, float]:
    """Microseconds a call: SB3's predict(), SB3's policy forward (the baseline) and the numpy copy."""
    import torch as th  # here, not at the top: building the CLI's parser imports this module

    from wisemove_sumo.backends.masked_dqn import MaskedDQN, q_function

    th.set_num_threads(1)
    figures: dict[str, float] = {}
    models = {name: MODELS_DIR / "options" / f"{name}.zip" for name in OPTIONS}
    for name, path in models.items():
        _time_option(figures, name, LearnedController(path), args.calls)
    dqn = MaskedDQN.load(MODELS_DIR / "high_level.zip", device="cpu")
    q = q_function(dqn.policy)
    x = _zero_observation(dqn.observation_space)

    def q_forward() -> None:
        with th.no_grad():
            dqn.q_net(th.as_tensor(x[None]))

    _time(
        figures,
        "high_level_q",
        args.calls,
        baseline=q_forward,
        predict=lambda: dqn.predict(x, deterministic=True),
        ours=lambda: q(x),
    )
    return figures


def _time_option(figures: dict[str, float], name: str, controller: LearnedController, calls: int) -> None:
    """Times one option's policy: SB3's predict and forward against the controller's numpy copy."""
    import torch as th  # here too: building the CLI's parser imports this module

    policy = controller.policy
    no_world = cast("World", None)  # a learned controller acts on its features alone, never reading the world
    x = _zero_observation(policy.observation_space)

    def forward() -> None:
        with th.no_grad():
            policy._predict(th.as_tensor(x[None]), deterministic=True)

    _time(
        figures,
        name,
        calls,
        baseline=forward,
        predict=lambda: policy.predict(x, deterministic=True),
        ours=lambda: controller.act(x, no_world),
    )


def _zero_observation(space: gym.Space) -> np.ndarray:
    """An all-zero observation of `space` (a Box: the policies here see feature vectors)."""
    if space.shape is None:
        raise ValueError(f"no shape in the policy's observation space {space}")
    return np.zeros(space.shape, np.float32)


def _time(figures: dict[str, float], name: str, calls: int, **fns: Callable[[], object]) -> None:
    times = {label: per_call(fn, number=calls) for label, fn in fns.items()}
    figures[f"{name}_sb3_predict_us"] = times["predict"] * 1e6
    figures[f"{name}_sb3_forward_us"] = times["baseline"] * 1e6
    figures[f"{name}_numpy_us"] = times["ours"] * 1e6
    figures[f"{name}_speedup_vs_forward"] = times["baseline"] / times["ours"]
