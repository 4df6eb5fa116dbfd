"""The ego's kinematic bicycle model (WiseMove paper, eq. (1)) with state-constrained RK4.

Heading `theta` is measured clockwise from north, as SUMO's angles are:
    X' = v sin(theta),  Y' = v cos(theta),  theta' = v tan(psi) / L,  v' = a,  psi' = rho
(the paper prints `tan(psi / L)`, a typo: the kinematic model divides the tangent by the wheelbase).
`(X, Y)` is the centre of the rear axle, the point this model is exact for; `front_bumper` and
`centre` convert to SUMO's reference point (the front bumper) and to the footprint's centre.

Constraints |a| <= a_max and |rho| <= rho_max clip the input; v >= 0 and |psi| <= psi_max are
state constraints: the step is split at the instant a bound is reached, so braking stops the car
exactly where the closed form says instead of integrating through negative speeds.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wisemove_sumo.errors import BicycleParamsError


def _unit_clip(u: float) -> float:
    """`u` clipped to [-1, 1]; NaN stays NaN."""
    return 1.0 if u > 1.0 else -1.0 if u < -1.0 else u


@dataclass(frozen=True)
class BicycleParams:
    """Ego dynamics and size, WiseMove's defaults, in SI units."""

    a_max: float = 2.0
    """Largest |acceleration| [m/s^2]."""
    rho_max: float = 1.0
    """Largest |steering rate| [rad/s]."""
    psi_max: float = 0.96
    """Largest |steering angle| [rad]."""
    wheelbase: float = 1.7
    """Distance between the axles, L [m]."""
    length: float = 4.5
    """Car length, bumper to bumper [m]."""
    width: float = 1.8
    """Car width [m]."""

    def __post_init__(self) -> None:
        """Raises BicycleParamsError (a ValueError) naming the bad field."""
        for name in ("a_max", "rho_max", "psi_max", "wheelbase", "length", "width"):
            if not getattr(self, name) > 0:
                raise BicycleParamsError(f"BicycleParams.{name} must be positive, got {getattr(self, name)!r}.")
        if self.wheelbase >= self.length:
            raise BicycleParamsError(
                f"BicycleParams.wheelbase ({self.wheelbase}) must be shorter than length ({self.length})."
            )
        if self.psi_max >= math.pi / 2:
            raise BicycleParamsError(f"BicycleParams.psi_max must be below pi/2 rad, got {self.psi_max}.")

    # The derived sizes are cached (the fields are frozen): `front_bumper` reads one twice a step.
    @functools.cached_property
    def rear_overhang(self) -> float:
        """Rear bumper to rear axle [m]; the axles sit centred in the body."""
        return (self.length - self.wheelbase) / 2

    @functools.cached_property
    def axle_to_front(self) -> float:
        """Rear axle to front bumper [m]."""
        return self.length - self.rear_overhang

    @functools.cached_property
    def axle_to_centre(self) -> float:
        """Rear axle to the footprint's centre [m]."""
        return self.length / 2 - self.rear_overhang

    def physical(self, action: Sequence[float] | np.ndarray) -> tuple[float, float]:
        """A normalised action in [-1, 1]^2 (the options' and policies' units), clipped, as
        (a [m/s^2], rho [rad/s]). Every option step calls it: the clip is written out, which gives
        what `np.clip` gives (NaN stays NaN) at a fifth of the cost."""
        return _unit_clip(float(action[0])) * self.a_max, _unit_clip(float(action[1])) * self.rho_max


@dataclass(frozen=True)
class BicycleState:
    """Continuous ego state x_veh of the paper plus the previous input u_prev (for jerk)."""

    x: float
    """Rear-axle X [m]."""
    y: float
    """Rear-axle Y [m]."""
    theta: float
    """Heading, clockwise from north [rad] (east = pi/2)."""
    v: float
    """Speed [m/s], never negative."""
    psi: float = 0.0
    """Steering angle [rad]."""
    a_prev: float = 0.0
    """Acceleration applied in the previous step [m/s^2]."""
    rho_prev: float = 0.0
    """Steering rate applied in the previous step [rad/s]."""


def front_bumper(state: BicycleState, params: BicycleParams) -> tuple[float, float]:
    """Centre of the front bumper, SUMO's reference point for a vehicle position."""
    d = params.axle_to_front
    return state.x + d * math.sin(state.theta), state.y + d * math.cos(state.theta)


def centre(state: BicycleState, params: BicycleParams) -> tuple[float, float]:
    """Centre of the footprint rectangle."""
    d = params.axle_to_centre
    return state.x + d * math.sin(state.theta), state.y + d * math.cos(state.theta)


def from_front_bumper(x: float, y: float, theta: float, v: float, params: BicycleParams) -> BicycleState:
    """The state whose front bumper is at (x, y), heading theta, wheels straight."""
    d = params.axle_to_front
    return BicycleState(x - d * math.sin(theta), y - d * math.cos(theta), theta, v)


def _rk4(
    x: float, y: float, th: float, v: float, psi: float, a: float, rho: float, h: float, inv_l: float
) -> tuple[float, float, float, float, float]:
    """One classical RK4 step of eq. (1) with constant input over h (stages written out: this runs
    every world step, and a nested derivative function would cost a closure per call)."""
    sin, cos, tan = math.sin, math.cos, math.tan
    hh = h / 2
    v2, psi2 = v + hh * a, psi + hh * rho
    v4, psi4 = v + h * a, psi + h * rho
    k1t = v * tan(psi) * inv_l
    k23t = v2 * tan(psi2) * inv_l  # theta' does not depend on theta: stages 2 and 3 share it
    k4t = v4 * tan(psi4) * inv_l
    th2, th3, th4 = th + hh * k1t, th + hh * k23t, th + h * k23t
    s = h / 6
    return (
        x + s * (v * sin(th) + 2 * v2 * sin(th2) + 2 * v2 * sin(th3) + v4 * sin(th4)),
        y + s * (v * cos(th) + 2 * v2 * cos(th2) + 2 * v2 * cos(th3) + v4 * cos(th4)),
        th + s * (k1t + 4 * k23t + k4t),
        v4,
        psi4,
    )


def _time_to_bound(value: float, rate: float, low: float, high: float, horizon: float) -> float:
    """Time within `horizon` until value + rate * t leaves [low, high] (horizon if never)."""
    if rate > 0 and value + rate * horizon > high:
        return max(0.0, (high - value) / rate)
    if rate < 0 and value + rate * horizon < low:
        return max(0.0, (low - value) / rate)
    return horizon


def step(state: BicycleState, a: float, rho: float, dt: float, params: BicycleParams) -> BicycleState:
    """Advances the ego by dt under input (a, rho), clipped to the bounds.

    Integration is split at the instants v reaches 0 or psi reaches +-psi_max; from there on the
    saturated rate is zero, so the constraints hold exactly and no state is clipped after the fact.
    """
    a = min(max(a, -params.a_max), params.a_max)
    rho = min(max(rho, -params.rho_max), params.rho_max)
    x, y, th, v, psi = state.x, state.y, state.theta, state.v, state.psi
    inv_l = 1.0 / params.wheelbase
    a_eff = 0.0 if (v <= 0.0 and a < 0.0) else a
    rho_eff = 0.0 if ((psi >= params.psi_max and rho > 0.0) or (psi <= -params.psi_max and rho < 0.0)) else rho
    remaining = dt
    while remaining > 1e-12:
        t_v = _time_to_bound(v, a_eff, 0.0, math.inf, remaining)
        t_psi = _time_to_bound(psi, rho_eff, -params.psi_max, params.psi_max, remaining)
        h = min(t_v, t_psi)
        if h > 0.0:
            x, y, th, v, psi = _rk4(x, y, th, v, psi, a_eff, rho_eff, h, inv_l)
        if h == t_v and h < remaining:
            v, a_eff = 0.0, 0.0
        if h == t_psi and h < remaining:
            psi, rho_eff = math.copysign(params.psi_max, rho_eff), 0.0
        remaining -= h
    return BicycleState(x, y, th, max(v, 0.0), min(max(psi, -params.psi_max), params.psi_max), a, rho)
