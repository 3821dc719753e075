"""Every code block of the README and of every docs page runs as a newcomer types it: in a fresh shell
(an empty environment but for PATH, HOME and the display-free basics), with the installed `nauscat`
command (the one beside this interpreter, as `. .venv/bin/activate` puts it on PATH), standing in a
folder laid out like the clone's root. `python` blocks run in a fresh interpreter of the venv; `sh`
blocks run line by line through `bash`; the shown `nauscat plan` output is what the command prints.

Blocks without a language, `text` and `console` blocks are output or synopses, not commands.

Not run here, and why: `apt-get` (root, network: `.ci/run` runs it); the `venv`/`pip install` steps of
the two commands (CI runs the second command itself; the first's `nauscat render` is run here);
`--window` (interactive until closed: `tests/test_window.py` renders through a window under Xvfb); and
the `bench`/`stability` examples (a minute or more each, over the suite's time budget:
`tests/test_bench.py` and `tests/test_stability.py` run the same code on small sweeps)."""
from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import REPO

PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
SKIP_PREFIXES = ("apt-get ", "python3 -m venv", ".venv/bin/pip", "python3 -m pip", ". .venv/bin/activate")
SLOW = ("bench", "stability")
VENV_BIN = Path(sys.executable).parent
NAUSCAT = shutil.which("nauscat", path=str(VENV_BIN))


def blocks():
    """(page, line, language, body) of every fenced block of every page."""
    out = []
    for page in PAGES:
        text = page.read_text()
        for m in FENCE.finditer(text):
            out.append((page, text[:m.start()].count("\n") + 1, m.group(1), m.group(2)))
    return out


BLOCKS = blocks()


def where(page: Path, line: int) -> str:
    return f"{page.relative_to(REPO)}:{line}"


def shell_commands():
    """(place, command line) of every command of the sh blocks that the test runs."""
    out = []
    for page, line, lang, body in BLOCKS:
        if lang != "sh":
            continue
        for i, text in enumerate(body.splitlines()):
            text = text.split("  #")[0].strip()
            parts = [p.strip() for p in text.split("&&")]
            parts = [p for p in parts if p and not p.startswith(SKIP_PREFIXES)]
            if not parts:
                continue
            command = " && ".join(p.replace(".venv/bin/nauscat", "nauscat", 1) for p in parts)
            argv = shlex.split(parts[0])
            if argv[:3] in ([".venv/bin/python", "-m", "pytest"], ["python3", "-m", "pytest"]):
                continue  # the test command itself
            assert argv[0] in ("nauscat", ".venv/bin/nauscat"), \
                f"{where(page, line + i + 1)}: a shell command the test does not know: {text}"
            if "--window" in argv or argv[1] in SLOW:
                continue
            out.append((where(page, line + i + 1), command))
    return out


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """A folder laid out like the clone's root (what the commands write lands here), and a HOME."""
    folder = tmp_path_factory.mktemp("clone")
    for name in ("projects", "shaders", ".nauscat-root", "bench", "docs"):
        os.symlink(REPO / name, folder / name)
    home = tmp_path_factory.mktemp("home")
    return folder, home


def fresh_env(home: Path) -> dict:
    env = {"PATH": f"{VENV_BIN}:/usr/local/bin:/usr/bin:/bin", "HOME": str(home), "LANG": "C.UTF-8"}
    for keep in ("NAUSCAT_CACHE", "LP_NUM_THREADS"):
        if keep in os.environ:
            env[keep] = os.environ[keep]
    return env


def test_the_pages_have_the_blocks_they_should():
    langs = [lang for _, _, lang, _ in BLOCKS]
    assert langs.count("python") >= 3 and langs.count("sh") >= 10
    assert len(shell_commands()) >= 12


needs_command = pytest.mark.skipif(NAUSCAT is None, reason=f"no installed `nauscat` command beside {sys.executable}")


@needs_command
@pytest.mark.parametrize("place, command", shell_commands(), ids=lambda v: v[:70])
def test_shell_command_runs_as_typed(scratch, place, command):
    folder, home = scratch
    r = subprocess.run(["bash", "--noprofile", "--norc", "-c", command], cwd=folder, capture_output=True,
                       text=True, timeout=300, env=fresh_env(home))
    # diff: 1 = warnings only, 2 = failures found (a result: the two ports differ), as documented
    ok = (0, 1, 2) if " diff " in f" {command} " else (0,)
    assert r.returncode in ok, f"{place}: {command}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
    assert "Traceback" not in r.stderr
    argv = shlex.split(command.split("&&")[-1])
    if "-o" in argv:
        out = folder / argv[argv.index("-o") + 1]
        assert out.exists(), f"{place}: {out} was not written"


@pytest.mark.parametrize("page, line, body", [(p, n, b) for p, n, lang, b in BLOCKS if lang == "python"],
                         ids=lambda v: where(v, 0)[:-2] if isinstance(v, Path) else str(v)[:20])
def test_python_block_runs_as_typed(scratch, page, line, body):
    folder, home = scratch
    r = subprocess.run([sys.executable, "-c", body], cwd=folder, capture_output=True, text=True,
                       timeout=300, env=fresh_env(home))
    assert r.returncode == 0, f"{where(page, line)}\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"


@needs_command
def test_the_shown_plan_output_is_what_plan_prints(scratch):
    folder, home = scratch
    shown_blocks = [(p, n, b) for p, n, _, b in BLOCKS if b.startswith("$ nauscat plan ")]
    assert shown_blocks
    for page, line, block in shown_blocks:
        command, *shown = block.rstrip("\n").splitlines()
        r = subprocess.run(["bash", "-c", command[2:]], cwd=folder, capture_output=True, text=True,
                           timeout=60, env=fresh_env(home))
        assert r.returncode == 0 and r.stdout.rstrip("\n").splitlines() == shown, where(page, line)


def test_every_image_a_page_shows_exists():
    missing = []
    for page in PAGES:
        text = page.read_text()
        for m in IMAGE.finditer(text):
            target = m.group(1)
            if re.match(r"\w+://", target):
                continue
            base = REPO if page.name == "README.md" else REPO / "docs"
            found = (base / target).is_file() or (page is not PAGES[0] and (REPO / target).is_file())
            if not found:
                missing.append(f"{where(page, text[:m.start()].count(chr(10)) + 1)}: {target}")
    assert not missing, "\n".join(missing)


def test_every_relative_link_of_the_readme_exists():
    text = PAGES[0].read_text()
    links = [t for t in re.findall(r"\]\(([^)\s#]+)", text) if not re.match(r"\w+://", t)]
    assert links
    assert [t for t in links if not (REPO / t).exists()] == []


def test_the_readme_is_short():
    assert len(PAGES[0].read_text().splitlines()) <= 250
