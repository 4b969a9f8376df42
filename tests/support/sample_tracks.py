"""Where the public sample GPS tracks are (``tools/sample_tracks.py`` fetches them;
``make test`` runs it first)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

FOLDER = Path(os.environ.get("PATHGLIDE_SAMPLE_TRACKS", Path(__file__).resolve().parents[2] / ".cache" / "sample-tracks"
                             / "gpxpy-1.6.2"))


def sample_tracks() -> list[Path]:
    """Every sample GPX file; a test that needs them fails (not skips) when they are missing."""
    files = sorted(FOLDER.glob("*.gpx"))
    if not (FOLDER / ".complete").exists() or not files:
        pytest.fail(f"The sample tracks are missing from {FOLDER}: run `make test`, or python tools/sample_tracks.py.")
    return files


def sample_track(name: str) -> Path:
    return next(p for p in sample_tracks() if p.name == name)
