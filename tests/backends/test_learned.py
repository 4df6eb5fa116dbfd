"""Loading trained policies: only the policy is built, and bad files say what is wrong."""

from __future__ import annotations

import re
import zipfile

import pytest

from wisemove_sumo.backends.learned import LearnedController, ModelFileError, load_policy
from wisemove_sumo.resources import MODELS_DIR

MODELS = MODELS_DIR


@pytest.mark.parametrize("name", ["options/Stop.zip", "high_level.zip"])
def test_a_policy_loads_without_optimizers(name):
    policy = load_policy(MODELS / name)
    assert not policy.training
    optimizers = [m.optimizer for m in policy.modules() if hasattr(m, "optimizer")]
    assert optimizers and not any(hasattr(o, "step") for o in optimizers)  # stand-ins, never a torch optimizer


def test_missing_corrupt_and_foreign_files_are_refused_with_the_fix(tmp_path):
    with pytest.raises(
        ModelFileError, match=re.escape("does not exist; train one with `wisemove-sumo train low-level`")
    ):
        LearnedController(tmp_path / "missing.zip")
    corrupt = tmp_path / "corrupt.zip"
    corrupt.write_bytes(b"not a zip archive")
    with pytest.raises(ModelFileError, match="is not an SB3 model archive"):
        load_policy(corrupt)
    foreign = tmp_path / "foreign.zip"
    with zipfile.ZipFile(foreign, "w") as archive:
        archive.writestr("data", '{"policy_class": 3}')
    with pytest.raises(ModelFileError, match="holds no SB3 policy"):
        load_policy(foreign)
