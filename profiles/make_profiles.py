"""Writes the shipped body profiles (profiles/*.csv) from their analytic
definitions; rerun after changing one: `python3 profiles/make_profiles.py`.
The format is described in README.md beside this file."""
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
HEADER = "s,half_width,half_height"


def write(name, comment, rows):
    lines = ["# " + c if c else "#" for c in comment]
    lines.append(HEADER)
    for s, a, b in rows:
        lines.append(f"{s!r},{a!r},{b!r}")
    (HERE / f"{name}.csv").write_text("\n".join(lines) + "\n")


def paper_default():
    """docs/model.md §2: half-ellipsoid head (l_h = 0.1, a_h = 0.04,
    b_h = 0.06), then a linear taper to a_t = 0.01, b_t = 0.04 at the tail."""
    lh, ah, bh, at, bt = 0.10, 0.04, 0.06, 0.01, 0.04
    rows = []
    steps = 16
    for k in range(steps + 1):
        theta = 0.5 * math.pi * k / steps
        # X = l_h (1 - cos theta) gives sqrt(1 - (1 - X/l_h)^2) = sin theta.
        s = lh if k == steps else lh * (1.0 - math.cos(theta))
        sine = 1.0 if k == steps else math.sin(theta)
        rows.append((s, ah * sine, bh * sine))
    rows.append((1.0, at, bt))
    return rows


SB, ST, WH, WT = 0.04, 0.95, 0.04, 0.01
HA, HB = 0.51, 0.08


def anguilliform_width(s):
    if s < SB:
        return math.sqrt(max(2.0 * WH * s - s * s, 0.0))
    if s < ST:
        return WH - (WH - WT) * ((s - SB) / (ST - SB)) ** 2
    return WT * (1.0 - s) / (1.0 - ST)


def anguilliform_height(s):
    return HB * math.sqrt(max(1.0 - ((s - HA) / HA) ** 2, 0.0))


def anguilliform():
    nose = [WH * (1.0 - math.cos(0.5 * math.pi * k / 12)) for k in range(12)]
    body = [round(0.04 + 0.01 * k, 10) for k in range(97)]
    return [(s, anguilliform_width(s), anguilliform_height(s)) for s in nose + body]


write(
    "paper_default",
    [
        "paper_default: the default parametric body of docs/model.md section 2",
        "as a table (L = 1: half-ellipsoid head l_h = 0.1, a_h = 0.04, b_h = 0.06, then a",
        "linear taper to a_t = 0.01, b_t = 0.04). The head is sampled at",
        "X = l_h (1 - cos theta), theta = k pi/32, where the ellipse is exact; the taper",
        "is linear, so its two end rows are exact. Made by profiles/make_profiles.py.",
    ],
    paper_default(),
)
write(
    "anguilliform",
    [
        "anguilliform: the body of Kern & Koumoutsakos 2006 (J. Exp. Biol. 209, 4841),",
        "also used by Gazzola et al. 2011 (J. Comput. Phys.): elliptic sections of half-axes",
        "w(s) (width) and h(s) (height), s = X/L, with",
        "  w = sqrt(2 w_h s - s^2)                  for s < s_b",
        "  w = w_h - (w_h - w_t) ((s - s_b)/(s_t - s_b))^2  for s_b <= s < s_t",
        "  w = w_t (1 - s)/(1 - s_t)                for s_t <= s <= 1",
        "  h = b sqrt(1 - ((s - a)/a)^2)",
        "s_b = 0.04, s_t = 0.95, w_h = 0.04, w_t = 0.01, a = 0.51, b = 0.08 (fractions of L).",
        "The height stays finite at the tail tip (h(1) = 0.022 L): the tail fin in height",
        "that gives Lighthill's tail thrust. Source of the constants: profiles/README.md.",
        "Sampled every 0.01 L behind s = 0.04 and at s = w_h (1 - cos theta) ahead of it.",
        "Made by profiles/make_profiles.py.",
    ],
    anguilliform(),
)
