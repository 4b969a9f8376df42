"""Orientation keys from CSV: quaternion rows, Euler rows, with and without a header."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pathglide.core.errors import SpecError
from pathglide.core.requests.options import read_options
from pathglide.core.tables import parse_orientation_keys, read_orientation_keys


def test_a_header_names_euler_columns_in_any_order():
    rows = parse_orientation_keys("rz,at,rx,ry\n90,1,0,0\n0,40,30,0\n")
    assert rows == [(1.0, 0.0, 0.0, 90.0), (40.0, 30.0, 0.0, 0.0)]


def test_without_a_header_five_fields_are_a_quaternion_and_four_are_euler_degrees():
    rows = parse_orientation_keys("1,1,0,0,0\n20,0,0,90\n")
    assert rows == [(1.0, 1.0, 0.0, 0.0, 0.0), (20.0, 0.0, 0.0, 90.0)]
    keys = read_options({"orientation": "keys", "orientation_keys": rows}, "test").orientation_keys
    # 90° about Z is the quaternion (cos 45°, 0, 0, sin 45°), built here by hand.
    assert np.allclose(keys[1], (20.0, math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)))


def test_a_quaternion_header_and_errors_name_the_line(tmp_path):
    f = tmp_path / "k.csv"
    f.write_text("at,w,x,y,z\n1,1,0,0,0\n2,1,0,zero,0\n")
    with pytest.raises(SpecError, match="line 3"):
        read_orientation_keys(f)
    with pytest.raises(SpecError, match="unknown column 'q'"):
        parse_orientation_keys("at,q\n1,2\n")
    with pytest.raises(SpecError, match="cannot read"):
        read_orientation_keys(tmp_path / "missing.csv")
