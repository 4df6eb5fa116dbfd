"""Making the controller an options-graph node names: a model file or the option's programmed rule."""

from __future__ import annotations

from pathlib import Path

from wisemove_sumo.backends.base import Controller
from wisemove_sumo.backends.junction_rules import GENERAL_CONTROLLERS
from wisemove_sumo.backends.learned import LearnedController
from wisemove_sumo.backends.programmed import PROGRAMMED_CONTROLLERS
from wisemove_sumo.resources import MODELS

PROGRAMMED_POLICY = "programmed"
"""The `policy` value that selects an option's hand-written rule instead of a model file."""
GENERAL_POLICY = "programmed-general"
"""The `policy` value that selects an option's hand-written rule for any junction (`junction_rules`)."""
PROGRAMMED_POLICIES = (PROGRAMMED_POLICY, GENERAL_POLICY)
"""The `policy` values that name a rule, not a model file."""


def controller_for(option: str, policy: str | Path) -> Controller:
    """The low-level controller of `option`: its programmed rule (`programmed`; for any junction
    `programmed-general`), or the SB3 model `policy` (a packaged model's name, `options/Stop.zip`,
    or a path; `resources.MODELS`).

    Raises:
        UnknownPackagedNameError: no packaged model and no file at that path (the message lists them).
        ModelFileError: the file is not an SB3 model.
    """
    if str(policy) == PROGRAMMED_POLICY:
        return PROGRAMMED_CONTROLLERS[option]()
    if str(policy) == GENERAL_POLICY:
        return GENERAL_CONTROLLERS[option]()
    return LearnedController(MODELS.resolve(policy))
