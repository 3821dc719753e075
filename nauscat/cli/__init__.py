"""The `nauscat` command line: argument parsing (parser.py), the commands (commands.py, studies.py), and
here the messages and exit codes (messages.py) — nothing else.

Run as a program (`nauscat ...`, `python -m nauscat ...`), each command works in a child process the
parent watches (isolate.py): Ctrl-C ends the command within a second even while the GL driver is busy
in one long draw, `--timeout` ends it when asked, a crash of the driver is reported, and the child's
temporary files are removed. Called as a function (`main([...])`, as tests do), it runs in-process
unless `--timeout` asks for the watcher."""
from __future__ import annotations

import os
import sys

from .messages import (EXIT_BAD_INPUT, EXIT_GL, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_OK, EXIT_TIMEOUT,  # noqa: F401
                       print_diagnostics, say)
from .parser import build_parser, parse


def main(argv: list[str] | None = None, *, isolate: bool = False) -> int:
    parser = build_parser()
    try:
        args = parse(parser, argv)
    except SystemExit as exc:  # argparse has printed why; give the code back to callers of main()
        return int(exc.code or 0)
    if args.version:
        from .. import __version__

        say(f"nauscat {__version__}")
        return EXIT_OK
    if args.command is None:
        parser.print_help()
        return EXIT_BAD_INPUT
    if (isolate or getattr(args, "timeout", None)) and args.command != "info" and not getattr(args, "window", False):
        from .isolate import run_watched

        return run_watched(lambda: run(args), args)
    return run(args)


def run(args) -> int:
    """One command, in this process: every failure a message and an exit code, never a traceback;
    warnings from libraries (numpy, Pillow, matplotlib) come out as nauscat's warnings."""
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        code = _run(args)
    for w in caught:
        say(f"warning: {w.category.__name__} from {w.filename.rsplit('/', 2)[-2] if '/' in w.filename else 'python'}"
            f": {w.message}", err=True)
    return code


def _run(args) -> int:
    from ..errors import NauscatError
    from .commands import COMMANDS, options_of

    try:
        return COMMANDS[args.command](args, options_of(args))
    except NauscatError as exc:
        print_diagnostics(exc.diagnostics)
        n = len(exc.errors)
        if n > 1:
            say(f"{n} errors", err=True)
        return 4 if args.command == "diff" else exc.exit_code
    except KeyboardInterrupt:
        say("interrupted", err=True)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # output piped into head & co.: stop quietly
        sys.stdout = open(os.devnull, "w")
        return EXIT_OK
    except MemoryError:
        say("error: out of memory (set NAUSCAT_MAX_MEMORY lower to have nauscat refuse such input up front)",
            err=True)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a bug in nauscat: say so plainly instead of a traceback
        if os.environ.get("NAUSCAT_DEBUG"):
            import traceback

            traceback.print_exc()  # printed here: a watched child ends with os._exit, which drops what is raised
            return EXIT_INTERNAL
        say(f"internal error: {type(exc).__name__}: {exc} (set NAUSCAT_DEBUG=1 for a traceback; please report it)",
            err=True)
        return EXIT_INTERNAL


def entry() -> None:
    """The `nauscat` program."""
    sys.exit(main(isolate=True))
