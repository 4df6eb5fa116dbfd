"""Named, normalised features of the ego's situation, from which each option selects its own.

Every feature is scaled to roughly [-1, 1] (the scale is in its docstring entry below), so the
options' networks see well-conditioned inputs. The paper's phi (its section 3.3) is such a
selection; the full-task observation keeps raw units instead (world/observation.py).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from wisemove_sumo.errors import ConfigError
from wisemove_sumo.world import World
from wisemove_sumo.world.observation import heading_error

FEATURE_RANGE = 40.0
"""Distances are divided by this [m]."""


def _leader_gap(world: World) -> float:
    leader = world.leader
    return 1.0 if leader is None else min(leader.gap, FEATURE_RANGE) / FEATURE_RANGE


def _leader_speed(world: World) -> float:
    leader = world.leader
    limit = world.intersection.speed_limit
    return 0.0 if leader is None else (leader.view.speed - world.ego.v) / limit


FEATURES: dict[str, Callable[[World], float]] = {
    "v": lambda w: w.ego.v / w.intersection.speed_limit,  # of the speed limit
    "psi": lambda w: w.ego.psi / w.config.ego.psi_max,
    "a_prev": lambda w: w.ego.a_prev / w.config.ego.a_max,
    "rho_prev": lambda w: w.ego.rho_prev / w.config.ego.rho_max,
    "lane_offset": lambda w: (
        (w.ego_view.lateral - w.ego_view.route.lane_offsets[w.ego_view.lane]) / (w.ego_view.route.lane_width / 2)
    ),  # of half a lane
    "heading_error": lambda w: heading_error(w.ego_view.heading, w.ego_view.route) / 0.5,  # of 0.5 rad
    "to_stop_line": lambda w: max(-1.0, min(1.0, -w.ego_view.s / FEATURE_RANGE)),  # positive before the line
    "to_junction_exit": lambda w: max(
        -1.0, min(1.0, (w.ego_view.route.junction_length - (w.ego_view.s - w.ego_view.length)) / 20.0)
    ),
    "leader_gap": _leader_gap,  # 1 without a leader
    "leader_speed": _leader_speed,  # leader minus ego speed, of the limit
    "in_stop_region": lambda w: float(w.atoms["in_stop_region"]),
    "has_stopped_in_stop_region": lambda w: float(w.atoms["has_stopped_in_stop_region"]),
    "highest_priority": lambda w: float(w.atoms["highest_priority"]),
    "intersection_is_clear": lambda w: float(w.atoms["intersection_is_clear"]),
    "in_intersection": lambda w: float(w.atoms["in_intersection"]),
    "veh_ahead": lambda w: float(w.atoms["veh_ahead"]),
}


def select(world: World, names: tuple[str, ...]) -> np.ndarray:
    """The named features as a float32 vector, in `names` order."""
    return np.array([FEATURES[n](world) for n in names], dtype=np.float32)


def check_names(names: tuple[str, ...], owner: str) -> None:
    """Raises ConfigError (a ValueError) naming any unknown feature (a typo in an option definition)."""
    unknown = [n for n in names if n not in FEATURES]
    if unknown:
        raise ConfigError(f"{owner}: unknown features {unknown}; known: {sorted(FEATURES)}.")


__all__ = ["FEATURES", "FEATURE_RANGE", "check_names", "select"]
