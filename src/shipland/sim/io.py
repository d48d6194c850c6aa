"""Result files, written atomically.

Every writer puts the data in a temporary file next to the target, fsyncs it and
then ``os.replace``s it over the target, so a reader sees either the old file or the
complete new one, never a partial file; on any failure the temporary file is removed
and the old file is left untouched.

JSON convention (``json_text``): NaN -> ``null``, +inf/-inf -> the strings ``"inf"`` /
``"-inf"`` (e.g. a settling time of a channel that never settles), numpy scalars and
arrays -> plain numbers and lists, keys sorted, indent 2.
"""

import json
import math
import os
import tempfile
from contextlib import contextmanager, suppress
from pathlib import Path

import numpy as np


def _current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_current_umask()


def _fsync_path(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(path):
    with suppress(OSError):  # not supported everywhere (e.g. Windows); best effort
        _fsync_path(path)


@contextmanager
def atomic_path(path):
    """Yield a temporary path in ``path``'s directory; on success it replaces ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, _FILE_MODE)  # mkstemp creates 0600
        _fsync_path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with suppress(OSError):
            os.unlink(tmp)
        raise
    _fsync_dir(path.parent)


def atomic_write_bytes(path, data):
    """Write ``data`` (bytes) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)


def atomic_write_text(path, text, encoding="utf-8"):
    """Write ``text`` to ``path`` atomically."""
    atomic_write_bytes(path, text.encode(encoding))


def to_jsonable(obj):
    """Plain JSON values: NaN -> None, +-inf -> "inf"/"-inf", numpy -> Python, tuples -> lists."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float):
        if math.isnan(obj):
            return None
        if math.isinf(obj):
            return "inf" if obj > 0 else "-inf"
        return obj
    if isinstance(obj, Path):
        return str(obj)
    if obj is None or isinstance(obj, (str, int, bool)):
        return obj
    raise TypeError(f"cannot write {type(obj).__name__} to JSON: {obj!r}")


def json_text(obj):
    """The JSON text of ``obj`` (see the module docstring), ending with a newline."""
    return json.dumps(to_jsonable(obj), indent=2, sort_keys=True, allow_nan=False) + "\n"


def write_json(path, obj):
    """Write ``obj`` as JSON to ``path`` atomically."""
    atomic_write_text(path, json_text(obj))


def write_netcdf(dataset, path):
    """Write an ``xarray.Dataset`` to ``path`` (netCDF) atomically."""
    with atomic_path(path) as tmp:
        dataset.to_netcdf(tmp)


def save_run(result, out_dir, summary):
    """Write ``scenario.toml``, ``timeseries.nc`` and ``summary.json`` (last) into ``out_dir``.

    ``summary``: the summary.json content (``experiments.metrics.run_summary``).
    Returns the written paths by name.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = {"scenario": out_dir / "scenario.toml", "timeseries": out_dir / "timeseries.nc",
             "summary": out_dir / "summary.json"}
    atomic_write_text(paths["scenario"], result.scenario.to_toml())
    write_netcdf(result.dataset(), paths["timeseries"])
    write_json(paths["summary"], summary)  # last: its presence marks a complete run directory
    return paths
