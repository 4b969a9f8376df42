"""Validate and build the extension zip with Blender's own tool (``blender_ext.py``).

The tool ships inside the ``bpy`` wheel and runs with plain Python, so no Blender
binary is needed.  Usage::

    python tools/build_extension.py [--output-dir dist]

Prints the path of ``pathglide-<version>.zip``.  Exits non-zero if Blender's
validator rejects the source or the zip, or if the zip holds anything that is not
part of the extension (tests, caches, virtual environments, development files).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Top-level entries allowed in the zip.
ALLOWED_TOP = {"__init__.py", "blender_manifest.toml", "LICENSE", "core", "addon", "presets"}
FORBIDDEN_PARTS = {"tests", "__pycache__", ".venv", "demo", "docs", "tools", ".git", "dist"}


def blender_tools() -> tuple[Path, Path]:
    """Paths of ``blender_ext.py`` and the valid-tags file inside the installed bpy wheel."""
    spec = importlib.util.find_spec("bpy")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("The bpy wheel is not installed in this Python (run `make venv`).")
    bpy_dir = Path(next(iter(spec.submodule_search_locations)))
    versions = sorted(p for p in bpy_dir.iterdir() if p.is_dir() and p.name[:1].isdigit())
    if not versions:
        raise SystemExit(f"No Blender data folder found in {bpy_dir}.")
    scripts = versions[-1] / "scripts"
    return (
        scripts / "addons_core" / "bl_pkg" / "cli" / "blender_ext.py",
        scripts / "modules" / "_bpy_internal" / "extensions" / "tags.py",
    )


def run_tool(*args: str, quiet: bool = False) -> None:
    tool, _ = blender_tools()
    result = subprocess.run([sys.executable, str(tool), *args], capture_output=True, text=True)
    if not quiet:
        sys.stdout.write(result.stdout)
    if result.returncode != 0:
        sys.stderr.write(result.stderr)
        raise SystemExit(f"blender_ext.py {args[0]} failed (exit {result.returncode}).")


def check_contents(zip_path: Path) -> list[str]:
    """Names in the zip that must not be shipped (empty when clean)."""
    bad = []
    with zipfile.ZipFile(zip_path) as zf:
        for name in zf.namelist():
            parts = name.split("/")
            if parts[0] not in ALLOWED_TOP or FORBIDDEN_PARTS.intersection(parts) or name.endswith((".pyc", ".blend")):
                bad.append(name)
    return bad


def build(output_dir: Path, quiet: bool = False) -> Path:
    """Validate the source, build the zip, validate the zip; return its path."""
    _, tags = blender_tools()
    valid_tags = f"--valid-tags={tags}"
    run_tool("validate", str(ROOT), valid_tags, quiet=quiet)
    manifest = tomllib.loads((ROOT / "blender_manifest.toml").read_text(encoding="utf-8"))
    output_dir.mkdir(parents=True, exist_ok=True)
    zip_path = output_dir / f"{manifest['id']}-{manifest['version']}.zip"
    zip_path.unlink(missing_ok=True)
    run_tool("build", "--source-dir", str(ROOT), "--output-filepath", str(zip_path), valid_tags, quiet=quiet)
    run_tool("validate", str(zip_path), valid_tags, quiet=quiet)
    bad = check_contents(zip_path)
    if bad:
        raise SystemExit(f"The zip holds files that are not part of the extension: {', '.join(bad[:10])}")
    return zip_path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output-dir", type=Path, default=ROOT / "dist")
    parser.add_argument("--quiet", action="store_true", help="print only the result")
    args = parser.parse_args(argv)
    zip_path = build(args.output_dir, quiet=args.quiet)
    if args.quiet:
        print(f"Extension for desktop Blender: {os.path.relpath(zip_path)} "
              "(Edit > Preferences > Get Extensions > Install from Disk)")
    else:
        print(zip_path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
