"""The clearance certificate: it proves what holds and catches what does not."""

from __future__ import annotations

import numpy as np
import pytest

from pathglide.core.avoidance.certify import bezier_controls, certify
from pathglide.core.avoidance.ground import Piece


def disc(x, y, r):
    return np.array([[[x, y]]], float), np.array([1]), np.array([r], float)


def test_a_line_through_a_disc_fails_with_the_true_depth_at_the_ends_or_below():
    ctrl = bezier_controls([Piece(np.array([0.0, 0.0]), np.array([10.0, 0.0]))])
    cert = certify(ctrl, *disc(5, 0.5, 1.0))
    assert cert.margin < 0
    assert cert.margin <= -0.5 + 1e-12  # the line comes 0.5 inside: the bound is no higher


def test_a_line_past_a_disc_gets_its_exact_margin():
    ctrl = bezier_controls([Piece(np.array([0.0, 0.0]), np.array([10.0, 0.0]))])
    cert = certify(ctrl, *disc(5, 2.0, 1.0))
    assert cert.margin == pytest.approx(1.0, abs=1e-12)
    assert cert.obstacle == 0


@pytest.mark.parametrize("turn", [0.3, np.pi / 2, np.pi, 1.9 * np.pi, -2.5])
def test_bezier_arcs_stay_outside_their_circle_and_within_3e_4(turn):
    r = 2.0
    start = np.array([r, 0.0])
    end = r * np.array([np.cos(turn), np.sin(turn)])
    ctrl = bezier_controls([Piece(start, end, 0, np.zeros(2), r, 0.0, turn)])
    t = np.linspace(0, 1, 2001)[:, None, None]
    b = ((1 - t) ** 3 * ctrl[:, 0] + 3 * t * (1 - t) ** 2 * ctrl[:, 1] + 3 * t**2 * (1 - t) * ctrl[:, 2]
         + t**3 * ctrl[:, 3])
    radial = np.linalg.norm(b, axis=-1) - r
    assert radial.min() >= -1e-12 and radial.max() <= 2.8e-4 * r
    # the certificate proves the arc stays out of a slightly smaller circle
    cert = certify(ctrl, *disc(0, 0, r * (1 - 1e-5)))
    assert 0 <= cert.margin <= r * 1e-5 + 2.8e-4 * r
    # and catches a circle the arc enters
    assert certify(ctrl, *disc(0, 0, r * 1.001)).margin < 0
