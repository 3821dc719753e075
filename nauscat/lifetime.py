"""Processes that end with their parent, however the parent ends.

A child nauscat starts (the CLI's worker, a study's pool workers, a model's Assimp reader) asks the
kernel to kill it when its parent ends (Linux's PR_SET_PDEATHSIG, SIGKILL), and checks once that the
parent is still the one it was started by (it may have ended before the request was made). Where
prctl is not there (not Linux), a daemon thread polls the parent's pid instead: the child then ends
within POLL seconds, unless it is inside one long call of C code."""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import threading
import time

PR_SET_PDEATHSIG = 1
POLL = 0.2


def _prctl_pdeathsig(sig: int) -> bool:
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, ctypes.c_ulong(sig), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def end_with_parent(parent: int | None = None) -> None:
    """Make this process end when its parent (pid `parent`, default: the current one) ends."""
    parent = os.getppid() if parent is None else parent
    if not _prctl_pdeathsig(signal.SIGKILL):
        threading.Thread(target=_watch, args=(parent,), name="nauscat-parent-watch", daemon=True).start()
    if os.getppid() != parent:  # the parent ended before the request: end now
        os._exit(1)


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(POLL)
    os._exit(1)


def pool_worker_init(parent: int, threads: int | None = None) -> None:
    """A process pool's initializer: end with the process that made the pool; share the cores."""
    end_with_parent(parent)
    if threads is not None:
        os.environ["LP_NUM_THREADS"] = str(threads)


def children(pid: int) -> list[int]:
    """The pids whose parent is `pid` (from /proc; empty where there is no /proc)."""
    out = []
    try:
        entries = os.listdir("/proc")
    except OSError:
        return out
    for entry in entries:
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry))
    return out


def alive(pid: int) -> bool:
    """Whether `pid` is running (a zombie is not)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False
