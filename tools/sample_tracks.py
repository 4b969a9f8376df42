"""Fetch public sample GPS tracks for the tests: the GPX files that gpxpy's source
distribution on PyPI carries (recorded rides and walks in Slovenia and Croatia, GPX 1.0 and
1.1, with and without times and elevations, routes, waypoints, empty segments).

They are not committed: they are gpxpy's (Apache License 2.0, its LICENSE.txt and
NOTICE.txt are kept beside them).  ``make test`` runs this once per checkout; the files
land in ``.cache/sample-tracks/`` and the archive is checked against its SHA-256, so
every machine tests against the same bytes.

Usage: ``python tools/sample_tracks.py [--dir DIR]`` (prints the folder).
"""

from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

PACKAGE = "gpxpy"
VERSION = "1.6.2"
SHA256 = "a72c484b97ec42b80834353b029cc8ee1b79f0ffca1179b2210bb3baf26c01ae"
ROOT = Path(__file__).resolve().parent.parent
DEFAULT_DIR = ROOT / ".cache" / "sample-tracks"
KEEP = ("LICENSE.txt", "NOTICE.txt")


def fetch(target: Path) -> Path:
    """The folder of sample tracks, fetched into ``target`` unless it is there already."""
    folder = target / f"{PACKAGE}-{VERSION}"
    done = folder / ".complete"
    if done.exists():
        return folder
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "--quiet", "--no-deps", "--no-binary", ":all:",
             "--dest", tmp, f"{PACKAGE}=={VERSION}"],
            check=True,
        )
        archive = next(Path(tmp).glob(f"{PACKAGE}-{VERSION}.tar.gz"))
        digest = hashlib.sha256(archive.read_bytes()).hexdigest()
        if digest != SHA256:
            raise SystemExit(f"{archive.name}: SHA-256 {digest}, expected {SHA256}; not using it.")
        folder.mkdir(parents=True, exist_ok=True)
        with tarfile.open(archive) as tar:
            for member in tar.getmembers():
                name = Path(member.name)
                wanted = (name.parent.name == "test_files" and name.suffix == ".gpx") or (
                    len(name.parts) == 2 and name.name in KEEP
                )
                if member.isfile() and wanted:
                    source = tar.extractfile(member)
                    assert source is not None
                    (folder / name.name).write_bytes(source.read())
    done.touch()
    return folder


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, default=DEFAULT_DIR, help="where to put them (default: %(default)s)")
    args = parser.parse_args(argv)
    print(fetch(args.dir))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
