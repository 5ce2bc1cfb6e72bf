"""The ``recon`` command line: the parser of every verb, and the one place that turns errors into
exit statuses. Each verb is a module of this package with ``add_parser(sub)`` and ``run(args)``
(rasterio's ``rio`` is the model): ``run``, ``check``, ``models``, ``render``, ``compare``,
``sweep``, ``fit``, ``montecarlo``, ``schema``, ``avoid``, ``validate`` and ``report``.

Exit status:

* 0 -- done;
* 1 -- standard output was closed early (``recon run ... | head -4``): nothing more is printed
  (:func:`recon.plumbing.terminal.closed_pipe`);
* 2 -- the input is at fault: exactly one line, ``FILE: FIELD: reason`` for scene errors, on
  standard error, and nothing is written;
* 130 -- Ctrl-C: ``fit``, ``montecarlo`` and ``sweep`` first write what finished.

Warnings (the scene's, the run's, a library's) are one ``warning: ...`` line each on standard
error (:mod:`recon.plumbing.terminal`); they never stop a command.

A verb module loads what it needs (numba, matplotlib, pymunk) inside its ``run``, so building the
parser stays quick: ``recon check`` and ``recon models`` load none of them.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from recon.cli import (avoid, check, compare, fit, models, montecarlo, render, report, run, schema, sweep,
                       validate)
from recon.errors import ReconError
from recon.plumbing.terminal import INTERRUPTED_STATUS, closed_pipe, install_warning_lines, one_line

__all__ = ["main", "console_main", "VERBS"]

#: every verb in the order ``recon --help`` lists them: its name, its module
VERBS = {"run": run, "check": check, "models": models, "render": render, "compare": compare, "sweep": sweep,
         "fit": fit, "montecarlo": montecarlo, "schema": schema, "avoid": avoid, "validate": validate,
         "report": report}

#: commands that own no worker process, thread or cluster once they return: the ``recon``
#: command ends their process without Python's teardown of its modules (see console_main)
_QUICK_EXIT = ("run", "check", "models", "render", "compare", "schema", "avoid", "report")
#: commands that simulate (the report: its convergence note reruns the scene): on a new machine
#: they first compile every kernel, once (recon.simulation.compiled.compile_kernels)
_SIMULATING = ("run", "sweep", "fit", "montecarlo", "validate", "avoid", "report")


def _parser() -> argparse.ArgumentParser:
    from recon.version import __version__

    p = argparse.ArgumentParser(prog="recon", description="Forensic reconstruction of road-traffic collisions.")
    p.add_argument("--version", action="version", version=f"recon {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for verb in VERBS.values():
        verb.add_parser(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``recon`` console script; returns the exit status (see the module doc)."""
    try:
        status = _main(argv)
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's flush at exit
        return status
    except BrokenPipeError:
        return closed_pipe()
    except KeyboardInterrupt as stop:
        print(f"interrupted: {stop}" if str(stop) else "interrupted", file=sys.stderr)
        return INTERRUPTED_STATUS


def console_main() -> None:
    """The ``recon`` console script and ``python -m recon``: :func:`main`, then the exit.

    With numba, pymunk and shapely loaded, Python's own teardown of the modules at exit takes
    about 0.13 s of a ``recon run`` that takes about a second. A command of ``_QUICK_EXIT``
    has written and closed its files by then; once standard output and error are flushed, and
    no other thread or child process runs, its process ends at once (``os._exit``) with the
    same status. Any other command, or a call of :func:`main` from Python, exits as usual.
    """
    import os
    import threading

    status = main()
    command = next((a for a in sys.argv[1:] if not a.startswith("-")), None)
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BrokenPipeError:
        pass
    if command in _QUICK_EXIT and threading.active_count() == 1 and not _has_children():
        os._exit(status)
    sys.exit(status)


def _has_children() -> bool:
    """Whether a child process started by multiprocessing still runs (none should, here)."""
    if "multiprocessing" not in sys.modules:
        return False
    import multiprocessing

    return bool(multiprocessing.active_children())


def _main(argv: Sequence[str] | None) -> int:
    install_warning_lines()
    args = _parser().parse_args(argv)
    try:
        if args.command in ("sweep", "fit", "montecarlo", "validate"):  # (run: after its painter has forked)
            from recon.simulation.compiled import skip_blas_probe

            skip_blas_probe()  # this process is the command's own: numba starts without scipy.linalg
        if args.command in _SIMULATING:
            from recon.simulation.compiled import compile_kernels

            compile_kernels()  # on a new machine: all of them now, in parallel, saying so; no later run compiles
        return VERBS[args.command].run(args)
    except ReconError as err:
        print(one_line(err) or type(err).__name__, file=sys.stderr)
        return 2
    except BrokenPipeError:
        raise
    except OSError as err:  # an output folder that cannot be made or written
        where = getattr(args, "out", None)
        print(f"--out {where}: {err.strerror or err}" if where else f"{err}", file=sys.stderr)
        return 2
