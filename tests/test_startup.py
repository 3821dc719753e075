"""`nauscat --help` starts fast: importing the command line loads neither numpy nor OpenGL nor the project
layer (issue 27 part 6); the pass classes still register on the project layer's first lookup."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _python(code: str) -> str:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True).stdout


def test_importing_the_cli_loads_no_numpy_moderngl_or_project_layer():
    out = _python("import sys, nauscat.cli\n"
                  "print(sorted(m for m in ('numpy', 'moderngl', 'lxml', 'nauscat.project', 'nauscat.passes',"
                  " 'dataclasses') if m in sys.modules))")
    assert out.strip() == "[]"


def test_help_runs_without_numpy():
    out = _python("import sys\nfrom nauscat.cli import main\ncode = main(['--help'])\n"
                  "print(code, 'numpy' in sys.modules)")
    assert out.split()[-2:] == ["0", "False"]


def test_the_pass_classes_register_on_the_first_lookup():
    out = _python("import sys\nfrom nauscat.project import classes\nassert 'nauscat.passes' not in sys.modules\n"
                  "print(type(classes.get('quad')).__name__, sorted(classes.table()))")
    assert out.startswith("QuadPass ")
    assert "'default'" in out and "'compute'" in out and "'depthmap'" in out
