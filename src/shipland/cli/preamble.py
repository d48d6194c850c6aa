"""What every command does before its work, in one helper (:func:`prepare`).

The order is the rule of docs/reliability.md, "every check before any work":

1. load and validate the scenario (``--set`` overrides and ``--seed``) and run the
   command's own argument checks: every problem at once, one ``CliError``;
2. refuse a missing optional extra, naming it (exit 2, before any work);
3. the output directory: ``--out`` as given or the default of the command's kind, and its
   policy (a ``ResultDir`` claimed for a result published whole, or a study's own check);
4. compile the kernels on a cold cache, with the one-time notice;
5. say what Ctrl-C leaves behind.
"""

import os
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from shipland.cli.app import CliError, interrupt_hint
from shipland.cli.format import echo
from shipland.config.schema import ScenarioError

#: the one-time compile notice (measured for `shipland run landing` from an empty cache on a
#: 2-core machine: 23-28 s, 39 s on one core, 2026-12-25; docs/performance.md, issue 21,
#: seventh round)
COMPILE_NOTICE = "compiling kernels (first use, 20-50 s)"
#: ``shipland warm``'s (every built-in kernel: 186 s on that machine, 344 s in one process)
WARM_NOTICE = "compiling every built-in kernel (3-6 min)"


def parse_sets(items):
    """``--set`` strings -> (list of (keys, value), list of error lines)."""
    from shipland.config.load import parse_override

    parsed, errors = [], []
    for item in items or ():
        try:
            keys, value = parse_override(item)
        except ScenarioError as e:
            errors += e.errors
            continue
        if not all(k.strip() for k in keys):
            errors.append(f"--set: {item!r}: empty part in the dotted key")
            continue
        parsed.append(([k.strip() for k in keys], value))
    return parsed, errors


def load_cli_scenario(source, sets=None, seed=None):
    """Load and validate a scenario with ``--set`` overrides (and ``--seed``).

    Raises ``ScenarioError`` listing every problem found (syntax and validation).
    """
    from shipland.config.load import load_scenario

    parsed, errors = parse_sets(sets)
    if seed is not None:
        parsed.append((["sim", "seed"], seed))
    try:
        sc = load_scenario(source, parsed)
    except ScenarioError as e:
        errors += e.errors
    if errors:
        raise ScenarioError(errors)
    return sc


def require_extras(*extras, command=None):
    """Refuse (exit 2, one line per missing extra naming it) before any work if an optional
    extra this command needs is not installed."""
    from shipland.config.extras import EXTRAS, missing

    what = f"{command} needs" if command else "needs"
    errors = []
    for extra in dict.fromkeys(extras):
        gone = missing(extra)
        if gone:
            errors.append(
                f"{what} {' and '.join(gone)} for {EXTRAS[extra][1]}: pip install 'shipland[{extra}]' (or 'shipland[all]')"
            )
    if errors:
        raise CliError(errors)


def out_dir_for(out, kind, name=None, seed=None, **parts):
    """``--out`` as given (checked not to be empty), or the default directory of ``kind``
    (``shipland.store.default_out_dir``)."""
    from shipland.store import check_out_path, default_out_dir

    if out is None:
        return default_out_dir(kind, name, seed, **parts)
    return check_out_path(out)


class _Spinner:
    """The one-time compile notice on stderr: a spinner on a terminal, one line elsewhere."""

    def __init__(self, stream=None, text=COMPILE_NOTICE):
        self.stream = stream or sys.stderr
        self.text = text
        self.thread = self.t0 = None
        self.done = threading.Event()

    def start(self):
        self.t0 = time.monotonic()
        tty = getattr(self.stream, "isatty", lambda: False)()
        if not tty:
            print(f"{self.text} ...", file=self.stream, flush=True)
            return
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _spin(self):
        frames = "|/-\\"
        k = 0
        while not self.done.wait(0.1):
            print(
                f"\r{frames[k % 4]} {self.text} {time.monotonic() - self.t0:4.0f} s",
                end="",
                file=self.stream,
                flush=True,
            )
            k += 1

    def stop(self):
        if self.t0 is None:
            return
        self.done.set()
        if self.thread is not None:
            self.thread.join()
            print("\r\033[K", end="", file=self.stream)  # clear the spinner line
        print(
            f"compiled kernels in {time.monotonic() - self.t0:.0f} s (cached for later runs)",
            file=self.stream,
            flush=True,
        )
        self.t0 = None


def warm_kernels(sc=None, every=False):
    """Before a command simulates: compile the kernels on a cold cache (a child process,
    ``ensure_compiled``), with the notice and spinner shown once: the built-in kernel
    specialised for the scenario ``sc`` (``core.switches``); without one (a command over
    many scenarios) the generic kernel, which this process then runs for all of them
    (``SHIPLAND_SPECIALISE=0``: one compilation instead of one per specialisation, the same
    numbers); ``every``: every shipped scenario's and the generic one (``shipland warm``)."""
    from shipland.sim.warm import GENERIC, ensure_compiled, scenario_switches, shipped_switches

    if every:
        switches = shipped_switches()
    elif sc is None:
        os.environ["SHIPLAND_SPECIALISE"] = "0"
        switches = GENERIC
    else:
        switches = scenario_switches(sc)
    spinner = _Spinner(text=WARM_NOTICE if every else COMPILE_NOTICE)
    try:
        ensure_compiled(notify=spinner.start, switches=switches)
    finally:
        spinner.stop()


def expect_note(sc, sets=None):
    """The scenario's declared expected failure, once, under its results (stdout)."""
    if sc.expect_failure:
        extra = " (with your --set overrides this may not apply)" if sets else ""
        echo(f"note: {sc.name} is expected to fail under its literal conditions{extra}: {sc.expect_failure}")


def uses_dask(scheduler):
    """True when ``--scheduler`` names a dask scheduler (the ``dask`` extra is needed)."""
    from shipland.experiments.schedulers import parse_scheduler

    return parse_scheduler(scheduler)[0] != "threads"


@dataclass
class Job:
    """What :func:`prepare` hands a command: its scenario, output directory and result
    directory (a ``ResultDir`` to enter, or None for a study that manages its own)."""

    sc: object = None
    out_dir: Path = None
    rd: object = None


def prepare(
    command,
    scenario=None,
    *,
    sets=None,
    seed=None,
    checks=(),
    extras=(),
    scheduler=None,
    kind=None,
    out=None,
    dir_seed="scenario",
    parts=None,
    identity=None,
    force=False,
    policy=None,
    warm=True,
    kept=None,
):
    """The five steps before a command's work (module docstring); returns a :class:`Job`.

    ``checks``: callables ``check(sc) -> [error lines]`` run with the scenario (None when it
    did not validate), all problems raised together. ``extras`` (plus ``dask`` when
    ``scheduler`` names one) are required. With ``kind``, the output directory is ``out`` or
    ``runs/<name>-<kind>-seed<S>-<parts>`` (S: the scenario's seed, or ``dir_seed``; None: no
    seed part), and then either
    ``identity`` (a dict, or ``identity(sc)``: a ``ResultDir`` of that identity, published whole) or ``policy``
    (``policy(sc, out_dir)``: a resumable study's own check) is applied. ``kept`` names what
    a resumable study keeps when interrupted ("chunks", "trials", ...).
    """
    errors, sc = [], None
    if scenario is not None:
        try:
            sc = load_cli_scenario(scenario, sets, seed)
        except ScenarioError as e:
            errors += e.errors
    for check in checks:
        errors += check(sc)
    if errors:
        raise CliError(errors)
    require_extras(*extras, *(["dask"] if uses_dask(scheduler) else []), command=command)
    job = Job(sc)
    if kind is None:
        return job
    name = sc.name if sc is not None else None
    if dir_seed == "scenario":
        dir_seed = sc.sim.seed if sc is not None else None
    job.out_dir = out_dir_for(out, kind, name, dir_seed, **(parts or {}))
    if identity is not None:
        from shipland.store import ResultDir

        ident = identity(sc) if callable(identity) else identity
        job.rd = ResultDir(job.out_dir, kind, identity=ident, force=force)  # the policy, before any work
    elif policy is not None:
        policy(sc, job.out_dir)
    if warm:
        warm_kernels(sc)
    if kept:
        verb = "continue" if kept == "trials" else "resume"
        interrupt_hint(f"the finished {kept} in {job.out_dir} are kept; rerun the same command to {verb}")
    else:
        interrupt_hint(f"nothing was written to {job.out_dir}; rerun the same command")
    return job
