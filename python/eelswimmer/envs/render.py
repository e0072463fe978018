"""The environments' pictures, drawn with Pillow's ImageDraw.

The FMU outputs three points of the body, not its backbone: the nose (head.x/y/z),
the centre of mass (com.x/y/z) and the tail tip (tail.x/y/z). The body drawn here is
a schematic: the quadratic curve through those three points (parametrised by the
chord lengths), thick at the head and thin at the tail. It shows where the swimmer
is, where it points and how it bends on average, not the travelling wave along it.

A view is a square panel that follows the centre of mass (`Scene.window` metres
across, WINDOW by default; a grid every GRID metres): from above (x right, y up) and, for the 3-D task, from the
side (x right, z up). Each shows the nose's recent path, the time, and the task's
marks: the set-point direction (an arrow from the nose), the depth
set-point (a dashed line), the waypoints (the active one filled).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from PIL import Image, ImageDraw, ImageFont

PANEL = 320  # px, side of a square view
WINDOW = 3.0  # m across a view, by default
GRID = 0.5  # m between grid lines
HEAD_WIDTH = 0.08  # m, drawn body width at the nose (body.head_half_width x 2)
TAIL_WIDTH = 0.02  # m, at the tail tip
ARROW = 0.7  # m, length of the set-point arrow
BODY_SAMPLES = 24

BACKGROUND = (236, 244, 250)
GRID_COLOUR = (205, 218, 230)
PATH_COLOUR = (90, 140, 200)
BODY_COLOUR = (40, 60, 80)
SETPOINT_COLOUR = (220, 90, 40)
WAYPOINT_COLOUR = (40, 150, 80)
TEXT_COLOUR = (20, 20, 20)


@dataclass
class Scene:
    """What a frame shows. Points are (x, y, z) in m, the episode frame (z up)."""
    body: list  # nose, centre of mass, tail tip
    path: list  # recent nose positions, oldest first
    time: float  # s since the episode's start
    views: tuple = ("top",)  # "top" and/or "side"
    heading_setpoint: float | None = None  # rad
    depth_setpoint: float | None = None  # m (z)
    waypoints: list = field(default_factory=list)  # (x, y) m
    active_waypoint: int = 0
    reach_radius: float = 0.5  # m
    window: float = WINDOW  # m across a view


def body_curve(nose, com, tail, samples: int = BODY_SAMPLES) -> np.ndarray:
    """samples x 3 points of the quadratic through nose (u = 0), centre of mass and tail
    (u = 1), the centre of mass at the fraction of the chord length it lies at."""
    p = np.array([nose, com, tail], dtype=float)
    a, b = np.linalg.norm(p[1] - p[0]), np.linalg.norm(p[2] - p[1])
    m = a / (a + b) if a + b > 0 else 0.5
    m = min(max(m, 0.05), 0.95)  # keeps the Lagrange basis finite for degenerate points
    u = np.linspace(0.0, 1.0, samples)[:, None]
    basis = ((u - m) * (u - 1) / m, u * (u - 1) / (m * (m - 1)), u * (u - m) / (1 - m))
    return basis[0] * p[0] + basis[1] * p[1] + basis[2] * p[2]


class View:
    """Metres to pixels for one panel, centred on (cx, cy) of the axes (i, j) of a point."""

    def __init__(self, axes: tuple[int, int], centre, origin_px: tuple[int, int], window: float):
        self.i, self.j = axes
        self.cx, self.cy = centre[self.i], centre[self.j]
        self.ox, self.oy = origin_px
        self.window = window
        self.scale = PANEL / window

    def at(self, a: float, b: float) -> tuple[float, float]:
        """Pixel of the coordinates a (rightwards) and b (upwards), m."""
        return (self.ox + PANEL / 2 + (a - self.cx) * self.scale,
                self.oy + PANEL / 2 - (b - self.cy) * self.scale)

    def px(self, point) -> tuple[float, float]:
        return self.at(point[self.i], point[self.j])


def _grid(draw: ImageDraw.ImageDraw, view: View) -> None:
    half = view.window / 2
    for centre, vertical in ((view.cx, True), (view.cy, False)):
        k = math.ceil((centre - half) / GRID)
        while k * GRID <= centre + half:
            if vertical:
                x = view.at(k * GRID, view.cy)[0]
                draw.line([(x, view.oy), (x, view.oy + PANEL)], fill=GRID_COLOUR)
            else:
                y = view.at(view.cx, k * GRID)[1]
                draw.line([(view.ox, y), (view.ox + PANEL, y)], fill=GRID_COLOUR)
            k += 1


def _dashed(draw, a, b, colour, dash: float = 8.0) -> None:
    length = math.dist(a, b)
    n = max(1, int(length / dash))
    for k in range(0, n, 2):
        t0, t1 = k / n, min(1.0, (k + 1) / n)
        draw.line([(a[0] + (b[0] - a[0]) * t0, a[1] + (b[1] - a[1]) * t0),
                   (a[0] + (b[0] - a[0]) * t1, a[1] + (b[1] - a[1]) * t1)], fill=colour, width=2)


def _arrow(draw, start, angle: float, length_px: float, colour) -> None:
    end = (start[0] + length_px * math.cos(angle), start[1] - length_px * math.sin(angle))
    draw.line([start, end], fill=colour, width=3)
    for side in (+1, -1):
        a = angle + math.pi + side * 0.45
        draw.line([end, (end[0] + 12 * math.cos(a), end[1] - 12 * math.sin(a))], fill=colour, width=3)


def _body(draw, view: View, curve: np.ndarray) -> None:
    scale = view.scale
    points = [view.px(p) for p in curve]
    n = len(points) - 1
    for k in range(n):
        width = (HEAD_WIDTH + (TAIL_WIDTH - HEAD_WIDTH) * k / n) * scale
        draw.line([points[k], points[k + 1]], fill=BODY_COLOUR, width=max(1, round(width)))
    r = HEAD_WIDTH * scale / 2
    x, y = points[0]
    draw.ellipse([x - r, y - r, x + r, y + r], fill=BODY_COLOUR)


def _panel(draw, font, scene: Scene, curve: np.ndarray, kind: str, origin_px) -> None:
    axes = (0, 1) if kind == "top" else (0, 2)
    view = View(axes, scene.body[1], origin_px, scene.window)
    _grid(draw, view)
    if kind == "top":
        for k, (wx, wy) in enumerate(scene.waypoints):
            x, y = view.at(wx, wy)
            active = k == scene.active_waypoint
            draw.ellipse([x - 6, y - 6, x + 6, y + 6], fill=WAYPOINT_COLOUR if active else None,
                         outline=WAYPOINT_COLOUR, width=2)
            if active:  # the circle within which it counts as reached
                r = scene.reach_radius * view.scale
                draw.ellipse([x - r, y - r, x + r, y + r], outline=WAYPOINT_COLOUR, width=1)
    if kind == "side" and scene.depth_setpoint is not None:
        y = view.at(view.cx, scene.depth_setpoint)[1]
        _dashed(draw, (view.ox, y), (view.ox + PANEL, y), SETPOINT_COLOUR)
    if len(scene.path) > 1:
        draw.line([view.px(p) for p in scene.path], fill=PATH_COLOUR, width=2)
    _body(draw, view, curve)
    if kind == "top" and scene.heading_setpoint is not None:
        _arrow(draw, view.px(scene.body[0]), scene.heading_setpoint, ARROW * view.scale, SETPOINT_COLOUR)
    label = "from above (x, y)" if kind == "top" else "from the side (x, z)"
    draw.text((origin_px[0] + 6, origin_px[1] + 4), label, fill=TEXT_COLOUR, font=font)
    draw.text((origin_px[0] + 6, origin_px[1] + PANEL - 16), f"grid {GRID:g} m", fill=TEXT_COLOUR, font=font)


def draw(scene: Scene) -> np.ndarray:
    """The frame: the views side by side, PANEL px high, as an HxWx3 uint8 array."""
    image = Image.new("RGB", (PANEL * len(scene.views), PANEL), BACKGROUND)
    font = ImageFont.load_default()
    curve = body_curve(*scene.body)
    for k, kind in enumerate(scene.views):
        # A panel of its own, pasted: what leaves a view is cut off at its border.
        panel = Image.new("RGB", (PANEL, PANEL), BACKGROUND)
        _panel(ImageDraw.Draw(panel), font, scene, curve, kind, (0, 0))
        image.paste(panel, (k * PANEL, 0))
    canvas = ImageDraw.Draw(image)
    for k in range(1, len(scene.views)):
        canvas.line([(k * PANEL, 0), (k * PANEL, PANEL)], fill=TEXT_COLOUR)
    canvas.text((PANEL * len(scene.views) - 80, 4), f"t = {scene.time:5.2f} s", fill=TEXT_COLOUR, font=font)
    return np.asarray(image, dtype=np.uint8)
