"""Where runs execute: threads in this process, or a dask scheduler, for any study.

``parse_scheduler(spec)`` checks a ``--scheduler`` value without importing dask;
``open_scheduler(spec, connect_timeout)`` connects (or starts a LocalCluster) and yields a
``distributed.Client`` (``None`` for threads). A study connects *before* it writes
anything, so an unreachable or silent scheduler costs at most ``connect_timeout``
seconds and leaves no files (docs/reliability.md). Every dask-backed command takes
``--scheduler`` and ``--scheduler-timeout`` (``shipland.cli.options.SchedulerOpt``,
``SchedulerTimeoutOpt``).
"""

import contextlib
import re
import threading
from contextlib import contextmanager

from shipland.config.schema import ScenarioError, short
from shipland.core.cores import available_cores, is_core_count

DEFAULT_CONNECT_TIMEOUT = 10.0  # s
MAX_CONNECT_TIMEOUT = 3600.0  # s


class SchedulerError(ScenarioError):
    """A bad or unreachable scheduler (a ``ValueError``; exit code 2); nothing was written."""


def parse_scheduler(spec):
    """None | 'threads' | 'local:K' | 'tcp://HOST:PORT' (also tls://, ws://...) -> (kind, value)."""
    if spec is None or spec == "" or spec == "threads":
        return "threads", None
    s = str(spec)
    if s == "local":  # a LocalCluster of --workers processes (``resolve_workers``)
        return "local", None
    m = re.fullmatch(r"local:(\d{1,4})", s)
    if m and 1 <= int(m.group(1)) <= 1024:
        return "local", int(m.group(1))
    if len(s) <= 300 and re.fullmatch(r"(tcp|tls|ws|wss|inproc|ucx)://[^\s\x00]+", s):
        return "address", s
    raise SchedulerError(
        [
            f"scheduler: {short(s, 80)} is not allowed: expected 'local' (--workers "
            f"processes), 'local:K' (K = 1 .. 1024 worker processes) or a dask "
            f"scheduler address like 'tcp://HOST:PORT'"
        ]
    )


def resolve_workers(spec, workers):
    """(scheduler spec, threads) for ``--workers N`` with ``--scheduler spec``: N threads in
    this process (default: every available core), or with ``--scheduler local`` a dask
    LocalCluster of N worker processes ('local:N'). :class:`SchedulerError` (one line) for N
    of 0, negative or more than the cores available, and where the scheduler already fixes
    the workers ('local:K', a running scheduler's address)."""
    kind, value = parse_scheduler(spec)
    cores = available_cores()
    if workers is not None and not is_core_count(workers):
        raise SchedulerError(
            [
                f"--workers: {short(workers)} is not allowed: expected a whole "
                f"number 1 .. {cores} (the cores this process may use)"
            ]
        )
    if kind == "threads":
        return spec, workers
    if kind == "local" and value is None:
        return f"local:{workers or cores}", None
    if workers is not None:
        where = f"'local:{value}' has {value}" if kind == "local" else "a running scheduler has its own"
        raise SchedulerError(
            [f"--workers: {where} worker processes; give the count once (--scheduler local --workers N)"]
        )
    return spec, None


def timeout_errors(timeout, option="--scheduler-timeout"):
    """Problems with a connect timeout in seconds (empty list: fine)."""
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not (0 < timeout <= MAX_CONNECT_TIMEOUT):
        return [f"{option}: {short(timeout)} is not allowed: expected seconds > 0 and <= {MAX_CONNECT_TIMEOUT:g}"]
    return []


def _connect(address, timeout):
    """``Client(address)`` that gives up after ``timeout`` s, whatever the peer does (a
    socket that accepts and never answers included): the connection is made in a helper
    thread and abandoned if it has not answered in time."""
    from distributed import Client

    box = {}

    class _Client(Client):
        def __init__(self, *args, **kwargs):
            box["obj"] = self  # kept, to be disarmed if the connection fails
            super().__init__(*args, **kwargs)

    def target():
        try:
            box["client"] = _Client(address, timeout=timeout, set_as_default=False)
        except BaseException as e:  # noqa: BLE001 - reported below
            box["error"] = e

    def disarm():
        """A half-made Client would try to close (20 s, then a traceback) when collected."""
        obj = box.get("obj")
        if obj is not None:
            obj.status = "closed"
            with contextlib.suppress(Exception):
                obj._loop_runner.stop()

    t = threading.Thread(target=target, name="shipland-dask-connect", daemon=True)
    t.start()
    t.join(timeout + 2.0)
    if t.is_alive() or "error" in box:
        disarm()
    if t.is_alive():
        raise SchedulerError(
            [
                f"scheduler: {short(address, 100)} did not answer within "
                f"{timeout:g} s (--scheduler-timeout); nothing was written"
            ]
        )
    if "error" in box:
        e = box["error"]
        raise SchedulerError(
            [
                f"scheduler: cannot connect to {short(address, 100)} within "
                f"{timeout:g} s ({type(e).__name__}: {short(str(e), 100)[1:-1]}); "
                f"nothing was written"
            ]
        )
    return box["client"]


@contextmanager
def dask_client(kind, value, connect_timeout=DEFAULT_CONNECT_TIMEOUT):
    """A ``distributed.Client`` for a parsed scheduler (``parse_scheduler``): ("local", K) a
    LocalCluster of K single-threaded worker processes, ("address", URL) a running
    scheduler connected within ``connect_timeout`` s; closed (and the cluster shut down)
    on exit. :class:`SchedulerError` if dask is missing or the scheduler does not answer."""
    from shipland.config.extras import MissingExtraError, require

    try:
        require("dask")
    except MissingExtraError as e:
        raise SchedulerError([f"scheduler: {e}"]) from None
    errors = timeout_errors(connect_timeout, "scheduler timeout")
    if errors:
        raise SchedulerError(errors)
    cluster = None
    if kind == "local":
        from distributed import Client, LocalCluster

        cluster = LocalCluster(
            n_workers=value or available_cores(),
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=40,
        )
        client = Client(cluster, set_as_default=False)
    else:
        client = _connect(value, float(connect_timeout))
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


@contextmanager
def open_scheduler(spec, connect_timeout=DEFAULT_CONNECT_TIMEOUT):
    """Yield a connected ``distributed.Client`` for ``spec`` (``None`` for threads); closes
    it (and a LocalCluster it started) at the end."""
    kind, value = parse_scheduler(spec)
    if kind == "threads":
        yield None
        return
    with dask_client(kind, value, connect_timeout) as client:
        yield client


__all__ = [
    "DEFAULT_CONNECT_TIMEOUT",
    "SchedulerError",
    "parse_scheduler",
    "open_scheduler",
    "dask_client",
    "timeout_errors",
    "available_cores",
    "resolve_workers",
]
