"""Atomic result writers: the old file survives a failed write and no temp files remain."""

import json
import math
import os

import numpy as np
import pytest

from shipland.sim import io


def test_atomic_write_replaces(tmp_path):
    p = tmp_path / "f.txt"
    io.atomic_write_text(p, "old")
    io.atomic_write_text(p, "new")
    assert p.read_text() == "new"
    assert os.listdir(tmp_path) == ["f.txt"]


def test_failed_replace_keeps_old_file(tmp_path, monkeypatch):
    p = tmp_path / "f.txt"
    p.write_text("old")

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(io.os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        io.atomic_write_text(p, "new")
    assert p.read_text() == "old"
    assert os.listdir(tmp_path) == ["f.txt"]


def test_writer_failing_midway_keeps_old_file(tmp_path):
    p = tmp_path / "timeseries.nc"
    p.write_bytes(b"old")

    class HalfDataset:
        def to_netcdf(self, path):
            with open(path, "wb") as f:
                f.write(b"partial")
            raise RuntimeError("writer crashed")

    with pytest.raises(RuntimeError, match="writer crashed"):
        io.write_netcdf(HalfDataset(), p)
    assert p.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["timeseries.nc"]


def test_unserialisable_json_keeps_old_file(tmp_path):
    p = tmp_path / "summary.json"
    io.write_json(p, {"a": 1})
    with pytest.raises(TypeError):
        io.write_json(p, {"a": object()})
    assert json.loads(p.read_text()) == {"a": 1}
    assert os.listdir(tmp_path) == ["summary.json"]


def test_json_conventions(tmp_path):
    p = tmp_path / "s.json"
    io.write_json(p, {"b": math.nan, "a": [math.inf, -math.inf, np.float64(1.5), np.int64(2)],
                      "c": np.array([[1, 2]]), "d": (True, None)})
    text = p.read_text()
    assert text.index('"a"') < text.index('"b"') < text.index('"c"')
    assert json.loads(text) == {"a": ["inf", "-inf", 1.5, 2], "b": None, "c": [[1, 2]],
                                "d": [True, None]}
    assert text.endswith("\n") and '\n  "a"' in text
