"""Command line: ``hipdyn init DIR`` (a project folder that runs the installed pipeline),
``hipdyn list``, ``hipdyn run CASE``, ``hipdyn table2``, ``hipdyn html NOTEBOOK OUT``,
``hipdyn archive``, ``hipdyn unpack ARCHIVE``, ``hipdyn path [FILE]``, ``hipdyn jit``; and the
workflow steps the Snakefile's rules run (:data:`hipdyn.cli.parser.USER_COMMANDS` are the
user's, ``hipdyn --help`` lists the others).

* :mod:`.parser` -- the subcommands and their arguments;
* :mod:`.cases`, :mod:`.spatial`, :mod:`.files` -- the handlers, each a call of one function
  of :mod:`hipdyn.runs` or of a writer or reader of :mod:`hipdyn.io`;
* :mod:`.signals`, :mod:`.errors` -- signals, held warnings and the one-line errors.

Errors in the configuration, a simulation or an archive are printed as one line on stderr,
with exit status 2 (configuration) or 1 (simulation, missing input, refused archive); no
output file is left behind.  SIGINT, SIGTERM and SIGHUP end a command the same way: one
line, status 128 + the signal's number, no partial or temporary file.
"""

from __future__ import annotations

import os
import signal
import sys

from ..config import ConfigError
from ..io.atomic import OutputError
from ..io.provenance import ProvenanceError
from .cases import (_cmd_chunk, _cmd_inputs, _cmd_list, _cmd_run, _cmd_study, _cmd_table1,  # noqa: F401
                    _cmd_table2)
from .errors import OPTIONAL, InputError, _no_configuration_here, _os_error_line
from .files import _cmd_archive, _cmd_html, _cmd_init, _cmd_jit, _cmd_path, _cmd_unpack  # noqa: F401
from .parser import DEFAULT_CONFIG, USER_COMMANDS, build_parser, finite_float, significant_digits  # noqa: F401
from .signals import Terminated, _held_runtime_warnings, _Interrupts, _redelivered_signals, _terminating_signals
from .spatial import (_cmd_spatial_case, _cmd_wear, _cmd_wear_compare, _cmd_wear_compare_table,  # noqa: F401
                      _cmd_wear_study, _cmd_wear_study_chunk, _cmd_worn_cup)


def main(argv=None):
    """Run one command; returns its exit status (module notes).  A RuntimeWarning raised by a
    command that fails is dropped (the one-line error says what went wrong); one raised by a
    command that succeeds is printed after it, one line each."""
    interrupts = _Interrupts()
    command = "hipdyn"
    held: list[str] = []
    with interrupts.installed(), _redelivered_signals(interrupts):
        try:
            args = build_parser().parse_args(argv)
            command = args.command
            if _no_configuration_here(args):
                return 2
            with _terminating_signals(), _held_runtime_warnings(held):
                rc = _run(args)
        except KeyboardInterrupt:  # outside the command itself (parsing, the handlers' set-up)
            rc = _interrupted(command)
        if rc == 0:
            for line in dict.fromkeys(held):
                print(f"hipdyn: warning: {line}", file=sys.stderr)
    return rc


def _interrupted(command: str) -> int:
    """Ctrl-C: one line and the shell's status for SIGINT; atomic writes leave no partial file."""
    print(f"hipdyn: interrupted ({command})", file=sys.stderr)
    return 130


def _run(args):
    try:
        return globals()[args.handler](args)
    except ConfigError as exc:
        print(f"hipdyn: config error: {exc}", file=sys.stderr)
        return 2
    except (OutputError, InputError, ProvenanceError) as exc:
        print(f"hipdyn: error: {exc}", file=sys.stderr)
        return 1
    except ModuleNotFoundError as exc:
        top = (exc.name or "").partition(".")[0]
        if top not in OPTIONAL:
            raise
        what, extra = OPTIONAL[top]
        print(f"hipdyn: error: {top} is not installed, and {what} need it: "
              f"pip install 'hipdyn[{extra}]', or run with solver.engine: solve_ivp", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return _interrupted(args.command)
    except Terminated as exc:
        # the shell's status for a signal: 128 + its number (143 SIGTERM, 129 SIGHUP)
        print(f"hipdyn: terminated by {signal.Signals(exc.signum).name} ({args.command})", file=sys.stderr)
        return 128 + exc.signum
    except BrokenPipeError:
        # the reader went away (hipdyn list | head): stop quietly, as other command-line tools do
        try:
            sys.stdout = open(os.devnull, "w")
        except OSError:
            pass
        return 0
    except OSError as exc:
        # any other file-system failure (no space, permission, a folder where a file belongs,
        # a missing parent): the path and the reason
        print(f"hipdyn: error: {_os_error_line(exc)}", file=sys.stderr)
        return 1
