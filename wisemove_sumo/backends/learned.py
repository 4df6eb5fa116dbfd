"""Learned controllers: a stable-baselines3 model saved as a .zip, run deterministically."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wisemove_sumo.backends.numpy_policy import UnsupportedPolicy, deterministic_actor
from wisemove_sumo.errors import WiseMoveError
from wisemove_sumo.world import World


class ModelFileError(WiseMoveError, FileNotFoundError):
    """Raised when a policy file is missing or is not a loadable SB3 model."""


def load_model(path: str | Path):
    """Loads an SB3 model for inference, whatever its algorithm.

    The archive names its policy class; the algorithm that owns that class loads it (DDPG models
    use TD3's policy and load as TD3, which predicts identically).
    """
    import stable_baselines3 as sb3
    from stable_baselines3.common.save_util import load_from_zip_file

    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"Policy file {str(path)!r} does not exist; train one with `python scripts/train.py` "
                             "or point to a shipped model under models/.")
    try:
        data, _, _ = load_from_zip_file(path, device="cpu", load_data=True)
    except Exception as err:  # a corrupt archive surfaces as many kinds of errors inside SB3
        raise ModelFileError(f"Policy file {str(path)!r} is not an SB3 model archive: {err}") from err
    module = getattr(data.get("policy_class"), "__module__", "")  # e.g. stable_baselines3.td3.policies
    algorithm = module.split(".")[1].upper() if module.startswith("stable_baselines3.") else ""
    if not hasattr(sb3, algorithm):
        raise ModelFileError(f"Policy file {str(path)!r} holds a {module or 'unknown'} policy, not one of SB3's.")
    return getattr(sb3, algorithm).load(path, device="cpu")


class LearnedController:
    """A trained SB3 policy behind the `Controller` interface.

    It acts with a numpy copy of the actor (`backends.numpy_policy`), which gives SB3's
    deterministic action at a tenth of the cost; policies that module cannot copy run through
    SB3's own forward pass. The copy is taken here: build a new controller after more training.
    """

    def __init__(self, model_or_path):
        self.model = load_model(model_or_path) if isinstance(model_or_path, (str, Path)) else model_or_path
        try:
            self._actor = deterministic_actor(self.model.policy)
        except UnsupportedPolicy:
            self._actor = None

    def act(self, features: np.ndarray, world: World) -> np.ndarray:
        # Options act in [-1, 1]^2, the actors' own tanh range, so no rescaling.
        if self._actor is not None:
            return self._actor(features)
        import torch as th

        with th.no_grad():
            action = self.model.policy._predict(th.as_tensor(features[None], dtype=th.float32), deterministic=True)
        return action[0].numpy()
