"""The command line's exit codes and messages (shared by the entry, the commands and the watcher)."""
from __future__ import annotations

import sys

EXIT_OK, EXIT_BAD_INPUT, EXIT_GL, EXIT_INTERNAL, EXIT_TIMEOUT, EXIT_INTERRUPTED = 0, 2, 3, 70, 124, 130


def say(text: str = "", err: bool = False) -> None:
    """Print, with terminal control characters escaped (names come from untrusted files)."""
    from ..errors import printable  # here, not at import: `nauscat --help` imports no dataclasses

    print(printable(text), file=sys.stderr if err else sys.stdout)


def print_diagnostics(diags) -> None:
    for d in diags:
        print(str(d), file=sys.stderr)
