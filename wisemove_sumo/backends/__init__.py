"""How a low-level controller is made, behind one interface: learned (SB3) or programmed (a rule).

Options and the hierarchy see only `Controller.act(features, world) -> action`, so a
hand-written option and a learned one plug in the same way (paper, section 3.2).
"""

from wisemove_sumo.backends.base import Controller
from wisemove_sumo.backends.factory import GENERAL_POLICY, PROGRAMMED_POLICIES, PROGRAMMED_POLICY, controller_for
from wisemove_sumo.backends.learned import LearnedController, load_policy
from wisemove_sumo.backends.programmed import PROGRAMMED_CONTROLLERS

__all__ = [
    "GENERAL_POLICY",
    "PROGRAMMED_CONTROLLERS",
    "PROGRAMMED_POLICIES",
    "PROGRAMMED_POLICY",
    "Controller",
    "LearnedController",
    "controller_for",
    "load_policy",
]
