"""Watching a command from outside: the work runs in a forked child, the parent waits for it.

The GL driver can spend minutes in one draw call, in C, where Python cannot see Ctrl-C; a parent that
only waits can. On Ctrl-C the parent lets the child stop by itself for a moment, then kills it; on
`--timeout` it kills it with a message; a child killed by a signal (a crash in the driver) is reported
as such. Either way the child's temporary files (named after its pid, see nauscat.files) are removed,
so what was there before stays and nothing half-written is left. No GL context exists before the fork.

The child ends with the parent however the parent ends: SIGTERM or SIGHUP to the parent kills the
child and cleans up as Ctrl-C does (exit 143 or 129), and a parent killed outright (SIGKILL) takes the
child with it (nauscat.lifetime: the kernel's parent-death signal)."""
from __future__ import annotations

import glob
import os
import signal
import sys
import time

GRACE = 0.3  # seconds the child gets to stop by itself after Ctrl-C
POLL = 0.02


def run_watched(work, args) -> int:
    from .messages import EXIT_INTERNAL, say

    sys.stdout.flush()
    sys.stderr.flush()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # the child: do the work, hand back its exit code
        code = EXIT_INTERNAL
        try:
            from ..lifetime import end_with_parent

            end_with_parent(parent)
            for sig in (signal.SIGTERM, signal.SIGHUP):
                signal.signal(sig, signal.SIG_DFL)
            code = work()
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code if isinstance(code, int) else EXIT_INTERNAL)
    timeout = getattr(args, "timeout", None)
    start = time.monotonic()
    previous = {sig: signal.signal(sig, _terminated) for sig in (signal.SIGTERM, signal.SIGHUP)}
    try:
        return _wait(pid, args, timeout, start)
    except _Terminated as ended:
        _kill(pid)
        _clean(pid, args)
        say(f"terminated by signal {ended.sig} ({signal.Signals(ended.sig).name}); nothing was written", err=True)
        return 128 + ended.sig
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class _Terminated(BaseException):
    def __init__(self, sig: int):
        super().__init__(sig)
        self.sig = sig


def _terminated(sig, _frame):
    raise _Terminated(sig)


def _wait(pid: int, args, timeout, start) -> int:
    from .messages import EXIT_GL, EXIT_INTERRUPTED, EXIT_TIMEOUT, say

    try:
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                break
            if timeout is not None and time.monotonic() - start > timeout:
                _kill(pid)
                _clean(pid, args)
                say(f"error: timed out after {timeout:g} s (--timeout); nothing was written", err=True)
                return EXIT_TIMEOUT
            time.sleep(POLL)
    except KeyboardInterrupt:
        deadline = time.monotonic() + GRACE
        while time.monotonic() < deadline:
            try:
                done, status = os.waitpid(pid, os.WNOHANG)
            except KeyboardInterrupt:
                break
            if done:
                break
            time.sleep(POLL)
        else:
            _kill(pid)
        _clean(pid, args)
        say("interrupted", err=True)
        return EXIT_INTERRUPTED
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        _clean(pid, args)
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        say(f"error: the command was killed by signal {sig} ({name}) — a crash in the OpenGL driver, or the system "
            "out of memory; nothing was written", err=True)
        return EXIT_GL
    code = os.WEXITSTATUS(status)
    if code != 0:
        _clean(pid, args)
    return code


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def _clean(pid: int, args) -> None:
    """Remove the temporary files and folders the child made next to its outputs."""
    from ..files import remove_temporaries

    folders = {os.path.dirname(os.path.abspath(p)) for p in (getattr(args, "output", None), getattr(args, "png", None))
               if p}
    for folder in folders:
        remove_temporaries(folder, pid)
    for path in glob.glob(os.path.join(os.getcwd(), f".nauscat-{pid}-*")):
        remove_temporaries(os.path.dirname(path), pid)
