"""Learned controllers: a stable-baselines3 model saved as a .zip, run deterministically."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from wisemove_sumo.backends.numpy_policy import NumpyMLP, UnsupportedPolicy, deterministic_actor
from wisemove_sumo.errors import ModelFileError
from wisemove_sumo.world import World

if TYPE_CHECKING:  # SB3 and torch are imported where used: about 2 s of a process's start
    import torch as th
    from stable_baselines3.common.base_class import BaseAlgorithm
    from stable_baselines3.common.policies import BasePolicy


class _NoOptimizer:
    """Stands in for the optimizers a policy builds: inference never steps them."""

    def __init__(self, params: Iterable[th.nn.Parameter], **kwargs: object) -> None:
        pass


def load_policy(path: str | Path) -> BasePolicy:
    """Loads the policy of an SB3 model archive for inference, whatever its algorithm.

    The policy is built as SB3 builds it (from the class and keyword arguments the archive
    records) but without the algorithm around it or its optimizers: creating a torch optimizer
    imports torch._dynamo, about 2 s of every process's start, for nothing inference uses.
    """
    from stable_baselines3.common.policies import BasePolicy
    from stable_baselines3.common.save_util import load_from_zip_file

    path = Path(path)
    if not path.is_file():
        raise ModelFileError(
            f"Policy file {str(path)!r} does not exist; train one with `wisemove-sumo train low-level` "
            "or name a packaged model (`wisemove-sumo graphs --models` lists them)."
        )
    try:
        data, params, _ = load_from_zip_file(path, device="cpu", load_data=True)
    except Exception as err:  # a corrupt archive surfaces as many kinds of errors inside SB3
        raise ModelFileError(f"Policy file {str(path)!r} is not an SB3 model archive: {err}") from err
    policy_class = None if data is None else data.get("policy_class")
    if (
        data is None
        or not (isinstance(policy_class, type) and issubclass(policy_class, BasePolicy))
        or "policy" not in (params or {})
    ):
        raise ModelFileError(
            f"Policy file {str(path)!r} holds no SB3 policy ({getattr(policy_class, '__name__', policy_class)!r})."
        )
    kwargs = {**data.get("policy_kwargs", {}), "optimizer_class": _NoOptimizer}
    policy = policy_class(data["observation_space"], data["action_space"], lambda _: 0.0, **kwargs)
    # SB3 types the archive's entries as tensors; each is a module's whole state dict.
    policy.load_state_dict(params["policy"])  # type: ignore[arg-type]
    policy.set_training_mode(False)
    return policy


class LearnedController:
    """A trained SB3 policy behind the `Controller` interface.

    It acts with a numpy copy of the actor (`backends.numpy_policy`), which gives SB3's
    deterministic action at a tenth of the cost; policies that module cannot copy run through
    SB3's own forward pass. The copy is taken here: build a new controller after more training.
    """

    def __init__(self, model_or_path: str | Path | BaseAlgorithm) -> None:
        self.policy = load_policy(model_or_path) if isinstance(model_or_path, (str, Path)) else model_or_path.policy
        """The SB3 policy (not the whole model: nothing here trains it)."""
        self._actor: NumpyMLP | None
        try:
            self._actor = deterministic_actor(self.policy)
        except UnsupportedPolicy:
            self._actor = None

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        # Options act in [-1, 1]^2, the actors' own tanh range, so no rescaling.
        if self._actor is not None:
            return self._actor(features)
        import torch as th

        with th.no_grad():
            action = self.policy._predict(th.as_tensor(features[None], dtype=th.float32), deterministic=True)
        return action[0].numpy()
