"""Policy inference: the numpy forward passes against SB3's, on the shipped models, in the same run."""

from __future__ import annotations

import argparse
from collections.abc import Callable

import numpy as np

from wisemove_sumo.benchmarks.timing import per_call
from wisemove_sumo.options import OPTIONS
from wisemove_sumo.resources import MODELS_DIR


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--calls", type=int, default=2000, help="calls per timed batch (default 2000)")


def run(args: argparse.Namespace) -> dict[str, float]:
    """Microseconds a call: SB3's predict(), SB3's policy forward (the baseline) and the numpy copy."""
    import torch as th  # here, not at the top: building the CLI's parser imports this module

    from wisemove_sumo.backends import LearnedController
    from wisemove_sumo.backends.masked_dqn import MaskedDQN, q_function

    th.set_num_threads(1)
    figures: dict[str, float] = {}
    models = {name: MODELS_DIR / "options" / f"{name}.zip" for name in OPTIONS}
    for name, path in models.items():
        controller = LearnedController(path)
        policy = controller.policy
        x = np.zeros(policy.observation_space.shape, np.float32)

        def forward() -> None:
            with th.no_grad():
                policy._predict(th.as_tensor(x[None]), deterministic=True)

        _time(
            figures,
            name,
            args.calls,
            baseline=forward,
            predict=lambda: policy.predict(x, deterministic=True),
            ours=lambda: controller.act(x, None),
        )
    dqn = MaskedDQN.load(MODELS_DIR / "high_level.zip", device="cpu")
    q = q_function(dqn.policy)
    x = np.zeros(dqn.observation_space.shape, np.float32)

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


def _time(figures: dict[str, float], name: str, calls: int, **fns: Callable[[], object]) -> None:
    times = {label: per_call(fn, number=calls) for label, fn in fns.items()}
    figures[f"{name}_sb3_predict_us"] = times["predict"] * 1e6
    figures[f"{name}_sb3_forward_us"] = times["baseline"] * 1e6
    figures[f"{name}_numpy_us"] = times["ours"] * 1e6
    figures[f"{name}_speedup_vs_forward"] = times["baseline"] / times["ours"]
