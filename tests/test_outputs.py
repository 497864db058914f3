"""Results are written whole or not at all (cablerobot.outputs)."""

from __future__ import annotations

import os
import stat

import pytest

from cablerobot.outputs import OutputError, atomic_write_json, atomic_write_text, staged_directory


def test_atomic_write_replaces_whole_file(tmp_path):
    path = tmp_path / "a" / "out.txt"
    atomic_write_text(path, "first")
    atomic_write_text(path, "second")
    assert path.read_text() == "second"
    assert [p.name for p in path.parent.iterdir()] == ["out.txt"]  # no temporary left over
    mode = stat.S_IMODE(os.stat(path).st_mode)
    assert mode & stat.S_IRGRP, "written with the usual permissions, not mkstemp's 0600"


def test_json_refuses_nan_and_leaves_nothing(tmp_path):
    path = tmp_path / "m.json"
    with pytest.raises(ValueError):
        atomic_write_json(path, {"x": float("nan")})
    assert not path.exists() and list(tmp_path.iterdir()) == []


def test_staged_directory_is_all_or_nothing(tmp_path):
    out = tmp_path / "results"
    with staged_directory(out) as stage:
        atomic_write_text(stage / "one.txt", "1")
        atomic_write_text(stage / "sub" / "two.txt", "2")
    assert (out / "one.txt").read_text() == "1" and (out / "sub" / "two.txt").read_text() == "2"
    with pytest.raises(RuntimeError), staged_directory(out) as stage:
        atomic_write_text(stage / "one.txt", "changed")
        raise RuntimeError("the run failed half-way")
    assert (out / "one.txt").read_text() == "1"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]  # stage removed


def test_unwritable_target_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(OutputError, match="cannot"):
        atomic_write_text(blocker / "inside.txt", "y")
