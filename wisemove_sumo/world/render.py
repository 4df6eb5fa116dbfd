"""A cheap top-down picture of the world as an RGB array (for `render()` and video wrappers).

Pure numpy: each polygon is filled by half-plane tests over its bounding box of pixels, so a
frame costs well under a millisecond at the default size and needs no display.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from wisemove_sumo.world.geometry import Polygon
from wisemove_sumo.world.intersection import Intersection

if TYPE_CHECKING:
    import gymnasium as gym

    from wisemove_sumo.world.world import World

    _EnvBase = gym.Env[Any, Any]
    """What `WorldRendering` is mixed into (for the type checker only: `close` is the env's)."""
else:
    _EnvBase = object

GRASS = (70, 110, 60)
ROAD = (90, 90, 90)
JUNCTION = (105, 105, 105)
STOP_LINE = (240, 240, 240)
EGO = (220, 30, 30)
NPC = (60, 130, 230)
NPC_WAITING = (250, 200, 40)


class TopDownRenderer:
    """Draws the intersection and vehicles into a square image covering `extent` metres around C."""

    def __init__(self, intersection: Intersection, size: int = 400, extent: float = 80.0):
        self.intersection = intersection
        self.size = size
        self.extent = extent
        self.scale = size / (2 * extent)
        self._background = np.empty((size, size, 3), dtype=np.uint8)
        self._background[:] = GRASS
        for piece in intersection.road:
            self._fill(self._background, piece, ROAD)
        self._fill(self._background, intersection.junction, JUNCTION)
        for frame in intersection.routes.values():
            half = frame.half_width
            a, b = frame.point(-0.4, -half), frame.point(0.0, half)
            c, d = frame.point(0.0, -half), frame.point(-0.4, half)
            self._fill(self._background, (a, c, b, d), STOP_LINE)

    def _pixels(self, poly: Polygon) -> np.ndarray:
        pts = np.asarray(poly, dtype=np.float64)
        cols = (pts[:, 0] + self.extent) * self.scale
        rows = (self.extent - pts[:, 1]) * self.scale
        return np.stack([cols, rows], axis=1)

    def _fill(self, image: np.ndarray, poly: Polygon, colour: tuple[int, int, int]) -> None:
        pts = self._pixels(poly)
        c0, r0 = np.floor(pts.min(axis=0)).astype(int)
        c1, r1 = np.ceil(pts.max(axis=0)).astype(int)
        c0, r0, c1, r1 = max(c0, 0), max(r0, 0), min(c1, self.size), min(r1, self.size)
        if c0 >= c1 or r0 >= r1:
            return
        cc, rr = np.meshgrid(np.arange(c0, c1) + 0.5, np.arange(r0, r1) + 0.5)
        inside_pos = np.ones(cc.shape, dtype=bool)
        inside_neg = np.ones(cc.shape, dtype=bool)
        n = len(pts)
        for i in range(n):
            (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
            cross = (x1 - x0) * (rr - y0) - (y1 - y0) * (cc - x0)
            inside_pos &= cross >= 0
            inside_neg &= cross <= 0
        image[r0:r1, c0:c1][inside_pos | inside_neg] = colour

    def draw_world(self, world: World) -> np.ndarray:
        """The world as it stands: ego red, NPCs blue, NPCs waiting at a stop line yellow."""
        shapes = [(world.ego_view.corners(), EGO)]
        for view, fl in zip(world.npc_views, world.npc_flags, strict=True):
            shapes.append((view.corners(), NPC_WAITING if fl.in_stop_region and fl.stopped else NPC))
        return self.draw(shapes)

    def draw(self, vehicles: Iterable[tuple[Polygon, tuple[int, int, int]]]) -> np.ndarray:
        """The background with each (footprint, colour) drawn on it, as an (size, size, 3) uint8 array."""
        image = self._background.copy()
        for footprint, colour in vehicles:
            self._fill(image, footprint, colour)
        return image


class WorldRendering(_EnvBase):
    """Mixin for the gymnasium envs that own a `World` as `self.world` (the episode's, one of
    `worlds` for a `WorldMix`): `render()` draws it top-down for `render_mode="rgb_array"`,
    `close()` closes every world too."""

    world: World
    worlds: tuple[World, ...] = ()
    """Every world the env owns, when it owns several (a `WorldMix`'s); empty: just `world`."""
    render_mode: str | None
    _renderer: TopDownRenderer | None = None

    def render(self) -> np.ndarray | None:
        """A top-down RGB picture (ego red, NPCs blue, NPCs waiting at a stop line yellow)."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None or self._renderer.intersection is not self.world.intersection:
            self._renderer = TopDownRenderer(self.world.intersection)
        return self._renderer.draw_world(self.world)

    def close(self) -> None:
        for world in self.worlds or (self.world,):
            world.close()
        super().close()
