"""Atomic output: the destination holds the old file or the new one, never half."""

from __future__ import annotations

import pytest

from pathglide.core.files import atomic_path, write_text_atomic


def test_success_replaces_the_file(tmp_path):
    dest = tmp_path / "out.json"
    dest.write_text("old")
    write_text_atomic(dest, "new")
    assert dest.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_failure_leaves_the_old_file_and_no_temporary(tmp_path):
    dest = tmp_path / "out.blend"
    dest.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        with atomic_path(dest) as tmp:
            tmp.write_bytes(b"half")
            raise RuntimeError("crash while writing")
    assert dest.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.blend"]


def test_nothing_written_is_an_error(tmp_path):
    dest = tmp_path / "out.blend"
    with pytest.raises(OSError, match="nothing was written"):
        with atomic_path(dest):
            pass
    assert not dest.exists()


def test_temporary_keeps_the_suffix_and_is_not_precreated(tmp_path):
    with atomic_path(tmp_path / "a.blend") as tmp:
        assert tmp.suffix == ".blend" and tmp.parent == tmp_path and not tmp.exists()
        tmp.write_bytes(b"x")
