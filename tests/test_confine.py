"""Confinement that holds (issue 25): no file outside the project is read or quoted, no script outruns
its bound, and a nauscat that ends, however it ends, leaves nothing running."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.conftest import REPO
from tests.test_untrusted import assert_clean_refusal, cli, heavy_project, quad_project

SECRET = "nauscat-confine-secret-2b7d"


def children(pid: int) -> list[int]:
    """The pids whose parent is `pid` (from /proc)."""
    out = []
    for entry in os.listdir("/proc"):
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
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


# ------------------------------------------------------------------------------- 6. process hygiene
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_the_worker_ends_within_a_second_of_its_parent(write_files, tmp_path, sig):
    project = heavy_project(write_files)
    out = tmp_path / "o.png"
    proc = subprocess.Popen([sys.executable, "-m", "nauscat", "render", str(project), "-o", str(out)], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 20
    while not children(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    (worker,) = children(proc.pid)
    time.sleep(1.5)  # into the draw
    t0 = time.monotonic()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    while alive(worker) and time.monotonic() - t0 < 5:
        time.sleep(0.02)
    assert not alive(worker) and time.monotonic() - t0 < 1.0
    assert proc.returncode == (143 if sig == signal.SIGTERM else -9)
    if sig == signal.SIGTERM:
        assert "terminated by signal 15" in err
    assert not out.exists() and not [p for p in tmp_path.iterdir() if "nauscat" in p.name]


def test_validate_and_plan_take_a_timeout(write_files):
    project = quad_project(write_files)
    for command in ("validate", "plan"):
        r = cli(command, project, "--timeout", "30")
        assert r.returncode == 0, r.stderr
    r = cli("validate", project, "--timeout", "-1")
    assert_clean_refusal(r)


POOL_SCRIPT = """
import concurrent.futures as cf, multiprocessing as mp, os, sys, time
from nauscat.studies.common import worker_init
if __name__ == "__main__":
    with cf.ProcessPoolExecutor(max_workers=2, mp_context=mp.get_context("spawn"), initializer=worker_init,
                                initargs=(1, os.getpid())) as pool:
        futures = [pool.submit(time.sleep, 600) for _ in range(2)]
        print("ready", flush=True)
        cf.wait(futures)
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL, signal.SIGINT])
def test_a_studys_pool_workers_end_with_their_parent(tmp_path, sig):
    """The studies' pools (bench, stability, --error-budget, reference) start their workers with
    worker_init: killed, terminated or interrupted, the parent leaves no worker and no resource
    tracker running (issue 26, part 5)."""
    script = tmp_path / "pool.py"
    script.write_text(POOL_SCRIPT)
    proc = subprocess.Popen([sys.executable, str(script)], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=dict(os.environ, PYTHONPATH=str(REPO)))
    assert proc.stdout.readline().strip() == "ready"
    deadline = time.monotonic() + 30
    while len(children(proc.pid)) < 3 and time.monotonic() < deadline:  # two workers and the tracker
        time.sleep(0.05)
    time.sleep(1.0)  # the workers are in their task
    spawned = children(proc.pid)
    assert len(spawned) >= 2
    t0 = time.monotonic()
    proc.send_signal(sig)
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:  # SIGINT: the pool waits for its tasks; the parent is then killed
        proc.kill()
        proc.wait()
        t0 = time.monotonic()
    while any(alive(p) for p in spawned) and time.monotonic() - t0 < 5:
        time.sleep(0.02)
    left = [p for p in spawned if alive(p)]
    assert not left and time.monotonic() - t0 < 1.0, left
