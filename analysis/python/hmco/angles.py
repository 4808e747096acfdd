"""Angles of engine/MODEL.md §5a: wrapping and winding numbers.

* `wind_deg(d)`: k = ceil((d − 180)/360), wrap = d − 360k ∈ (−180, 180] — round(d/360) with half
  turns toward −∞ (d = 180 → k = 0, d = −180 → k = −1, d = 540 → k = 1), the one rounding for
  which d = wrap + 360k. `wrap_deg(x)` is its wrap, `winding(theta, beta)` its k.
* x_deg = x_rad · DEG_PER_RAD, DEG_PER_RAD = 180/π (the C++ summary's factor).
"""
from __future__ import annotations

import math

import numpy as np

DEG_PER_RAD = 180.0 / math.pi


def wrap_deg(x):
    """Wrap degrees to (−180, 180]: x − 360·ceil((x − 180)/360) (see wind_deg)."""
    return wind_deg(x)[1]


def wind_deg(d):
    """(k, wrap) of an angle difference d [deg]: k = ceil((d − 180)/360), wrap = d − 360k ∈ (−180, 180]."""
    d = np.asarray(d, dtype=float)
    k = np.ceil((d - 180.0) / 360.0)
    return k, d - 360.0 * k


def wrap_rad(x):
    """Wrap radians to (−π, π]."""
    x = np.asarray(x, dtype=float)
    return x - 2 * np.pi * np.ceil((x - np.pi) / (2 * np.pi))


def winding(theta_rad, beta_rad):
    """Winding number k: which alias β + 2πk the angle θ is nearest, half turns toward −∞ (wind_deg)."""
    d = (np.asarray(theta_rad, float) - np.asarray(beta_rad, float)) * DEG_PER_RAD
    return wind_deg(d)[0]
