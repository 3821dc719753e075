"""Fuzzing the loader, the CLI and the runtime with hypothesis.

Seeds are real projects: every project under projects/ (earth-from-space, sunrise, demo) and, when
it is there, the Nau3D corpus in ../shared/nau3d-projects. Each example copies nothing: the seeds are
copied once per module into a temporary workspace (with projects/common, shaders/ and the
.nauscat-root marker, so relative paths stay valid); an example overwrites the seed's .xml and/or
its .mlib in that workspace with a mutated text, runs the property, and puts the original back.

Properties
- loader (`nauscat.load`, default and lenient): returns a Project or raises NauscatError whose every
  error is located (`path:line:col: error: ...`, line >= 1); never another exception, never longer
  than LOAD_BUDGET_S (a SIGALRM timer stops a hang), never a file written (an audit hook records
  every open-for-writing, mkdir, rename, remove... during the load; the workspace's file list, sizes
  and mtimes are compared before/after). Lenient never refuses what the default mode loads.
- CLI: `main(["validate", path])` returns 0 (exactly when the load succeeds) or 2, and never prints a
  traceback or an "internal error".
- render: projects/earth-from-space/unity.xml with silly but parseable numbers, 16x16 on the shared
  context: renders or raises NauscatError; the context has no GL error afterwards.

Example counts. NAUSCAT_FUZZ_EXAMPLES (default 360) is the total for the three loader-level
properties, split 50 % repo seeds / 25 % corpus seeds / 25 % CLI; NAUSCAT_FUZZ_RENDER_EXAMPLES
(default 40) is the render property's. Defaults: 180 + 90 + 90 loader-level examples (each loads
twice, default and lenient; the CLI one loads once and runs `validate` once), 40 renders at 16x16,
plus 15 regression tests; about 25 s in all on the 2-core llvmpipe machine. Without the env
variable the runs are derandomized (the same examples every CI run); with it, hypothesis draws at
random, so pass `--hypothesis-seed=N` to reproduce a run. The longer run is documented in
bench/FUZZ.md. Set NAUSCAT_FUZZ_REPORT=path.json to write the outcome counts of a run.

The tests at the end pin the bugs these properties found (tracebacks, unlocated errors, runaway
reads and allocations), fixed since; a device as a library file (/dev/zero) is tried only there,
in a memory-limited child process.
"""
from __future__ import annotations

import collections
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import nauscat
from nauscat.errors import NauscatError
from nauscat.project.model import Project

REPO = Path(__file__).resolve().parents[1]
CORPUS = REPO.parent / "shared" / "nau3d-projects"

TOTAL = int(os.environ.get("NAUSCAT_FUZZ_EXAMPLES", "360"))
RENDER_EXAMPLES = int(os.environ.get("NAUSCAT_FUZZ_RENDER_EXAMPLES", "40"))
DERANDOMIZE = "NAUSCAT_FUZZ_EXAMPLES" not in os.environ
LOAD_BUDGET_S = 2.0  # a load takes ~20 ms here; 100x that is a hang or a blow-up, not noise
HANG_S = 10.0  # SIGALRM stops a load stuck for this long, so the run reports instead of hanging


def _share(fraction: float) -> int:
    return max(5, round(TOTAL * fraction))


def fuzz_settings(n: int):
    return settings(max_examples=n, deadline=None, database=None, derandomize=DERANDOMIZE,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                           HealthCheck.data_too_large, HealthCheck.filter_too_much])


# ------------------------------------------------------------------------------------------- seeds

_MLIB_REF = re.compile(r"""<materialLib\b[^>]*?\bfilename\s*=\s*["']([^"']+)["']""", re.IGNORECASE)


def _seeds(root: Path, xmls: list[Path], prefix: str) -> list[tuple[str, tuple[str, ...]]]:
    """(project path, its existing material libraries), relative to the workspace."""
    from nauscat.project.loader import resolve_path

    out = []
    for xml in sorted(xmls):
        text = xml.read_bytes().decode("utf-8", "replace")
        if "<project" not in text:
            continue
        libs = []
        for rel in _MLIB_REF.findall(text):
            path, exists = resolve_path(str(xml.parent), rel)
            path = Path(path)
            if exists and path.is_file() and root in path.resolve().parents:
                libs.append(prefix + path.resolve().relative_to(root.resolve()).as_posix())
        out.append((prefix + xml.relative_to(root).as_posix(), tuple(dict.fromkeys(libs))))
    return out


REPO_SCENES = ("earth-from-space", "sunrise", "demo")
REPO_SEEDS = _seeds(REPO, [p for s in REPO_SCENES for p in (REPO / "projects" / s).glob("*.xml")], "")
CORPUS_SEEDS = _seeds(CORPUS, list(CORPUS.rglob("*.xml")), "corpus/") if CORPUS.is_dir() else []

# outcome counts of this run, by test: written to $NAUSCAT_FUZZ_REPORT and documented in bench/FUZZ.md
COUNTS: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)


@pytest.fixture(scope="module", autouse=True)
def _report():
    yield
    path = os.environ.get("NAUSCAT_FUZZ_REPORT")
    if path:
        Path(path).write_text(json.dumps({k: dict(sorted(v.items())) for k, v in sorted(COUNTS.items())},
                                         indent=1) + "\n")


@pytest.fixture(scope="module")
def workspace(tmp_path_factory) -> Path:
    ws = tmp_path_factory.mktemp("fuzz")
    (ws / ".nauscat-root").write_text("")
    for scene in REPO_SCENES + ("common",):
        shutil.copytree(REPO / "projects" / scene, ws / "projects" / scene)
    shutil.copytree(REPO / "shaders", ws / "shaders")
    if CORPUS.is_dir():
        shutil.copytree(CORPUS, ws / "corpus")
    (ws / "cwd").mkdir()
    return ws


# --------------------------------------------------------------------------- what the loader may do

class Hang(BaseException):
    """Raised by SIGALRM; a BaseException so that no `except Exception` in nauscat swallows it."""


@contextmanager
def time_limit(seconds: float):
    def on_alarm(signum, frame):
        raise Hang(f"still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND
_WRITE_EVENTS = {"os.mkdir", "os.rename", "os.replace", "os.remove", "os.rmdir", "os.symlink", "os.link",
                 "os.truncate", "os.chmod", "os.chown", "os.utime", "shutil.copyfile", "shutil.copymode",
                 "shutil.copystat", "shutil.rmtree", "shutil.move", "os.mkfifo", "os.mknod"}


class _WriteAudit:
    """An audit hook (installed once; it cannot be removed) that records writes while armed."""

    def __init__(self):
        self.armed = False
        self.seen: list[tuple] = []
        sys.addaudithook(self)

    def __call__(self, event: str, args: tuple) -> None:
        if not self.armed:
            return
        if event == "open":
            path, mode, flags = (tuple(args) + (None, None, None))[:3]
            writing = (isinstance(mode, str) and any(c in mode for c in "wax+")) or \
                      (isinstance(flags, int) and flags & _WRITE_FLAGS)
            if writing and "__pycache__" not in str(path):  # the import system's .pyc cache is not the loader
                self.seen.append((event, path, mode, flags))
        elif event in _WRITE_EVENTS and "__pycache__" not in str(args[:1]):
            self.seen.append((event,) + tuple(args))

    @contextmanager
    def watch(self):
        self.seen = []
        self.armed = True
        try:
            yield self.seen
        finally:
            self.armed = False


AUDIT = _WriteAudit()


def snapshot(root: Path) -> dict[str, tuple[int, int]]:
    out = {}
    for folder, dirs, files in os.walk(root):
        for name in dirs + files:
            p = os.path.join(folder, name)
            st_ = os.lstat(p)
            out[os.path.relpath(p, root)] = (st_.st_size, st_.st_mtime_ns) if name in files else (-1, 0)
    return out


_LOCATED = re.compile(r"^.+:\d+:\d+: error: ", re.S)


def assert_located(exc: NauscatError) -> None:
    assert exc.errors, f"a refusal without any error diagnostic: {exc!r}"
    for d in exc.errors:
        assert d.location is not None, f"error without a location: {d}"
        line, col = d.location.line_col
        assert line >= 1 and col >= 1, f"error at line {line}, column {col}: {d}"
        assert _LOCATED.match(str(d)), f"error not formatted as path:line:col: {d}"


def checked_load(path: Path, ws: Path, **kw):
    """Load under the timer and the write audit; returns the Project or the NauscatError."""
    before = snapshot(ws)
    start = time.perf_counter()
    result = None
    with AUDIT.watch() as writes:
        try:
            with time_limit(HANG_S):
                result = nauscat.load(str(path), **kw)
        except NauscatError as exc:
            result = exc
    elapsed = time.perf_counter() - start
    assert elapsed < LOAD_BUDGET_S, f"load took {elapsed:.2f} s"
    assert not writes, f"the loader wrote: {writes}"
    assert snapshot(ws) == before, "the loader changed the workspace"
    if isinstance(result, NauscatError):
        assert_located(result)
    else:
        assert isinstance(result, Project), type(result)
    return result


# -------------------------------------------------------------------------------------- mutations

_COMMENT = re.compile(r"<!--.*?-->", re.S)
_TAG = re.compile(r"""<(/?)([A-Za-z_][\w:.\-]*)((?:[^<>"']|"[^"]*"|'[^']*')*?)(/?)>""")
_ATTR = re.compile(r"""([A-Za-z_][\w:.\-]*)\s*=\s*(?:"([^"]*)"|'([^']*)')""")
_NUMBER = re.compile(r"^\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*$")
_ENUM = re.compile(r"^[A-Z][A-Z0-9_]+$")
_CONSTANT = re.compile(r"""<constant\b[^>]*?\bname\s*=\s*["']([^"']+)["']""")


def _masked(text: str) -> str:
    return _COMMENT.sub(lambda m: " " * len(m.group(0)), text)


def element_spans(text: str) -> list[tuple[int, int]]:
    """(start, end) of every element, start tag to end tag (comments ignored)."""
    spans, stack = [], []
    for m in _TAG.finditer(_masked(text)):
        closing, name, _, self_closing = m.groups()
        if closing:
            for depth in range(len(stack) - 1, -1, -1):
                if stack[depth][0] == name:
                    spans.append((stack[depth][1], m.end()))
                    del stack[depth:]
                    break
        elif self_closing:
            spans.append((m.start(), m.end()))
        else:
            stack.append((name, m.start()))
    return spans


def attributes(text: str) -> list[tuple[str, str, int, int, str]]:
    """(tag, attribute, value start, value end, value) of every quoted attribute."""
    out = []
    for m in _TAG.finditer(_masked(text)):
        if m.group(1):
            continue
        body_at = m.start(3)
        for a in _ATTR.finditer(m.group(3)):
            g = 2 if a.group(2) is not None else 3
            out.append((m.group(2), a.group(1), body_at + a.start(g), body_at + a.end(g), a.group(g)))
    return out


BAD_NUMBERS = ["1e999", "-1e999", "-5", "-1", "0", "-0", "nan", "NaN", "inf", "-inf", "abc", "", " ", "1,2",
               "1 2", "0x10", "99999999999", "-99999999999", "18446744073709551617", "1e308", "4.9e-324",
               "1.5.5", "--1", "+", ".", "1e", "e5", "true", "\u0661\u0662", "\uff11\uff12",
               "9" * 4000, "-" + "9" * 4000, "0." + "0" * 4000 + "1", "9" * 5000, "-" + "9" * 5000]
WRONG_TYPES = ["abc", "true", "Earth", "x y z", "INNER OUTER", "{1}", "[1,2]", "'1'", "&lt;1&gt;", "&", "\u00e9t\u00e9"]
SILLY_NAMES = ["", "0", "1e999", "::", "Unity::", "::x", "a::b::c", "__nau_material_lib", "*", " ",
               "\u00dcn\u00efc\u00f6d\u00e9", "a" * 500, "&amp;", "&#60;"]
WRONG_ENUMS = ["", "0", "NONE", "PERSPECTIVEE", "RGBA33F", "DEPTH_COMPONENT99", "RUN_NEVER", "quad", "default",
               "compute", "optix", "\u00c4\u00d6\u00dc", "FLOAT VEC3"]
SIZES = ["0", "-1", "-512", "1", "2", "3", "16384", "16385", "65536", "1000000", "99999999999", "4294967296",
         "4294967297", "1e9", "1e30", "-1e30", "0.5", "output"]
SIZE_ATTRS = {"width", "height", "SLICES", "STACKS", "DIVISIONS", "LENGTH", "size"}
SIZE_TAGS = {"SIZE", "SAMPLES", "LAYERS", "LEVELS", "WIDTH", "HEIGHT", "DEPTH", "FOV", "NEAR", "FAR", "UNIT",
             "ORDER"}
NAME_ATTRS = {"name", "fromLibrary", "toLibrary", "toMaterial", "fromMaterial", "material", "uniform", "default",
              "sameas", "id"}
ENUM_ATTRS = {"class", "type", "component", "context", "internalFormat", "data", "mode"}
FILE_ATTRS = {"filename", "vs", "ps", "gs", "tc", "te", "cs", "file"}
MARKUP = ["<!--", "-->", "<![CDATA[", "]]>", "<!DOCTYPE", '<!DOCTYPE p [<!ENTITY e "x">]>', "<!ENTITY", "<?", "?>",
          "<?xml version='1.0'?>", "</", "<", ">", "/>", "&", "&e;", "&amp", "&#0;", "&#x110000;",
          "&#99999999999999999999;", '"', "'", "=", "<a", "</project>", "</materialLib>", "<project name='x'>",
          "&#" + "9" * 5000 + ";", "\x00", "\ufeff", "\r", "\t", "<assets>", "<\u00c0", "</\u00c0", "<materialLibs><materialLib filename='x.mlib'/></materialLibs>"]
ENCODINGS = ["utf-16", "utf-32", "latin-1", "cp1252", "ascii", "bogus-enc", "utf-8-sig", "cp037", "utf-7",
             "punycode", "unicode_escape", "utf-16-be", "idna", "undefined"]


class Case:
    """What a mutation may know: the file it mutates and the names of its project's files."""

    def __init__(self, data, own: str, project: str, libs: tuple[str, ...]):
        self.data, self.own, self.project, self.libs = data, own, project, libs
        self.applied: list[str] = []

    def draw(self, strategy, label=None):
        return self.data.draw(strategy, label=label)

    def offset(self, text: str) -> int:
        return self.draw(st.integers(0, len(text)), "offset")

    def pick(self, items, label):
        return self.draw(st.sampled_from(items), label) if items else None


def _replace(text: str, span, value: str) -> str:
    return text[:span[2]] + value + text[span[3]:]


def _constants(text: str) -> set[str]:
    return set(_CONSTANT.findall(text))


def m_truncate(text, c):
    return text[:c.offset(text)]


def m_delete_element(text, c):
    span = c.pick(element_spans(text), "element")
    return text[:span[0]] + text[span[1]:] if span else text


def m_duplicate_element(text, c):
    span = c.pick(element_spans(text), "element")
    return text[:span[1]] + text[span[0]:span[1]] + text[span[1]:] if span else text


def _numeric(text):
    consts = _constants(text)
    return [a for a in attributes(text) if _NUMBER.match(a[4]) or a[4].strip() in consts
            or a[1] in ("SLICES", "STACKS")]


def m_bad_number(text, c):
    a = c.pick(_numeric(text), "numeric attribute")
    return _replace(text, a, c.pick(BAD_NUMBERS, "bad number")) if a else text


def m_wrong_type(text, c):
    a = c.pick(_numeric(text), "numeric attribute")
    if a is not None and c.draw(st.booleans(), "number slot"):
        return _replace(text, a, c.pick(WRONG_TYPES, "string"))
    a = c.pick([a for a in attributes(text) if a[1] in NAME_ATTRS], "name attribute")
    if a is None:
        return text
    value = c.draw(st.one_of(st.sampled_from(SILLY_NAMES), st.sampled_from(BAD_NUMBERS[:20])), "name")
    return _replace(text, a, value)


def m_bad_enum(text, c):
    consts = _constants(text)
    cands = [a for a in attributes(text) if (_ENUM.match(a[4]) and a[4] not in consts) or a[1] in ENUM_ATTRS]
    a = c.pick(cands, "enum attribute")
    if a is None:
        return text
    wrong = c.draw(st.one_of(st.sampled_from(WRONG_ENUMS),
                             st.sampled_from([a[4].lower(), a[4] + "X", a[4][:-1], a[4].title()])), "enum")
    return _replace(text, a, wrong)


def m_size(text, c):
    consts = _constants(text)
    cands = [a for a in attributes(text)
             if a[1] in SIZE_ATTRS or (a[0] in SIZE_TAGS and a[1] in ("value", "width", "height", "x", "y"))
             or (a[0] == "constant" and a[1] == "value")
             or (a[0] == "constant" and any(k in a[4] for k in ("SLICES", "STACKS", "SAMPLES")))]
    cands = [a for a in cands if a[4] not in consts or a[0] == "constant"]
    a = c.pick(cands, "size attribute")
    if a is None:  # give the file a target size to chew on
        at = c.offset(text)
        return text[:at] + f'<SIZE width="{c.pick(SIZES, "w")}" height="{c.pick(SIZES, "h")}" />' + text[at:]
    return _replace(text, a, c.pick(SIZES, "size"))


def m_library(text, c):
    cands = [a for a in attributes(text) if a[1] in FILE_ATTRS]
    a = c.pick(cands, "file attribute")
    if a is None:
        return text
    parent = Path(c.project).parent.name
    choices = [Path(c.own).name, Path(c.project).name, "missing.mlib", "nope/../missing.mlib",
               "/nonexistent/dir/x.mlib", Path(c.own).name.upper(), "..\\" + parent + "\\" + Path(c.own).name,
               "a" * 300, "missing.plib", "x.xml", "", ".", "..", "./", "/dev/null"] + [Path(p).name for p in c.libs]
    # not /dev/zero: see test_material_library_that_is_a_device_is_a_located_error
    return _replace(text, a, c.pick(choices, "file"))


def m_markup(text, c):
    at = c.offset(text)
    return text[:at] + c.pick(MARKUP, "markup") + text[at:]


def m_binary(text, c):
    junk = c.draw(st.binary(min_size=1, max_size=64), "junk").decode("utf-8", "surrogateescape")
    at = c.offset(text)
    return text[:at] + junk + text[at:]


def m_unicode(text, c):
    junk = c.draw(st.text(st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=30), "unicode")
    a = c.pick(attributes(text), "attribute") if c.draw(st.booleans(), "into a value") else None
    if a is not None:
        return _replace(text, a, junk)
    at = c.offset(text)
    return text[:at] + junk + text[at:]


def m_encoding(text, c):
    enc = c.pick(ENCODINGS, "encoding")
    decl = f'<?xml version="1.0" encoding="{enc}"?>'
    if text.lstrip().startswith("<?xml"):
        end = text.find("?>")
        return decl + text[end + 2:] if end >= 0 else decl + text
    return decl + "\n" + text


def _snippets(c) -> list[str]:
    n, f = c.pick(SIZES, "number"), c.pick([Path(c.own).name, "missing.mlib", ""], "file")
    return [
        '<folder name="." />', '<folder name="../common" />', '<folder name="missing" />', f'<folder name="{f}" />',
        f'<file name="{f}" />', f'<materialLib filename="{f}" />', f'<constant name="C" value="{n}" />',
        f'<geometry name="g" type="SPHERE" SLICES="{n}" STACKS="{n}" />', '<geometry name="g" type="AXIS" />',
        f'<geometry name="g" type="GRID" DIVISIONS="{n}" LENGTH="{n}" />',
        f'<attribute type="RENDERER" name="n" data="INT" value="{n}" />',
        f'<renderTarget name="r"><SIZE width="{n}" height="{n}" /><colors><color name="c" internalFormat="RGBA" />'
        '</colors></renderTarget>',
        '<pass class="quad" name="q" />', '<pass class="compute" name="q" />', '<camera name="Globe" />',
        f'<valueof uniform="u" type="RENDERER" component="{c.pick(WRONG_ENUMS, "component")}" />',
        f'<texture name="t" UNIT="{n}" />', '<scene name="Earth" />', '<light name="Sun" />',
        f'<map fromMaterial="*" toLibrary="Unity" toMaterial="{c.pick(SILLY_NAMES, "material")}" />',
        '<lua script="x.lua" />', '<preScript file="x.lua" script="f" />', '<interface />']


def m_insert_element(text, c):
    starts = [m.end() for m in _TAG.finditer(_masked(text)) if not m.group(1) and not m.group(4)]
    at = c.pick(starts, "after start tag")
    if at is None:
        return text
    return text[:at] + c.pick(_snippets(c), "element") + text[at:]


MUTATIONS = {f.__name__[2:]: f for f in (m_truncate, m_delete_element, m_duplicate_element, m_bad_number,
                                         m_wrong_type, m_bad_enum, m_size, m_library, m_markup, m_binary,
                                         m_unicode, m_encoding, m_insert_element)}


def mutate(text: str, c: Case) -> str:
    for _ in range(c.draw(st.integers(1, 3), "mutations")):
        name = c.draw(st.sampled_from(sorted(MUTATIONS)), "mutation")
        c.applied.append(name)
        text = MUTATIONS[name](text, c)
    return text


def _read(path: Path) -> str:
    return path.read_bytes().decode("utf-8", "surrogateescape")


@contextmanager
def mutated_project(ws: Path, data, seeds):
    """Overwrite a seed's project and/or library with mutated texts; restore them afterwards."""
    project, libs = data.draw(st.sampled_from(seeds), "seed")
    targets = [project]
    if libs:
        which = data.draw(st.sampled_from(["xml", "mlib", "both"]), "target")
        lib = data.draw(st.sampled_from(libs), "library")
        targets = {"xml": [project], "mlib": [lib], "both": [project, lib]}[which]
    originals = {t: (ws / t).read_bytes() for t in targets}
    applied = []
    try:
        for t in targets:
            c = Case(data, t, project, libs)
            text = mutate(_read(ws / t), c)
            (ws / t).write_bytes(text.encode("utf-8", "surrogateescape"))
            applied += c.applied
        yield ws / project, applied
    finally:
        for t, raw in originals.items():
            (ws / t).write_bytes(raw)


# ------------------------------------------------------------------------------------- properties

def _load_both(path: Path, ws: Path, counts: collections.Counter):
    strict = checked_load(path, ws)
    lenient = checked_load(path, ws, lenient=True)
    if not isinstance(strict, NauscatError):
        assert not isinstance(lenient, NauscatError), f"lenient refuses what the default mode loads:\n{lenient}"
    counts["examples"] += 1
    counts["default:" + ("refused" if isinstance(strict, NauscatError) else "loaded")] += 1
    counts["lenient:" + ("refused" if isinstance(lenient, NauscatError) else "loaded")] += 1
    return strict


@fuzz_settings(_share(0.5))
@given(data=st.data())
def test_mutated_repo_projects_load_or_are_refused_with_located_errors(workspace, monkeypatch, data):
    monkeypatch.chdir(workspace / "cwd")  # anything written relative to the cwd lands in the workspace
    with mutated_project(workspace, data, REPO_SEEDS) as (path, applied):
        _load_both(path, workspace, COUNTS["repo"])
        COUNTS["repo-mutations"].update(applied)


@pytest.mark.skipif(not CORPUS_SEEDS, reason="../shared/nau3d-projects is not available")
@fuzz_settings(_share(0.25))
@given(data=st.data())
def test_mutated_corpus_projects_load_or_are_refused_with_located_errors(workspace, monkeypatch, data):
    monkeypatch.chdir(workspace / "cwd")
    with mutated_project(workspace, data, CORPUS_SEEDS) as (path, applied):
        _load_both(path, workspace, COUNTS["corpus"])
        COUNTS["corpus-mutations"].update(applied)


@fuzz_settings(_share(0.25))
@given(data=st.data())
def test_cli_validate_of_mutated_projects_exits_0_or_2_without_traceback(workspace, monkeypatch, capsys, data):
    from nauscat.cli import main

    monkeypatch.chdir(workspace / "cwd")
    monkeypatch.delenv("NAUSCAT_DEBUG", raising=False)
    from nauscat.studies import lints

    with mutated_project(workspace, data, REPO_SEEDS + CORPUS_SEEDS) as (path, _applied):
        # validate is load plus the studies' lints (an impossible atmosphere is an error there)
        loaded = not isinstance(checked_load(path, workspace, lints=lints.ALL), NauscatError)
        capsys.readouterr()
        with time_limit(HANG_S):
            rc = main(["validate", str(path)])
        out, err = capsys.readouterr()
    assert rc in (0, 2), f"exit {rc}\n{err}"
    assert rc == (0 if loaded else 2), f"validate exits {rc} but load {'succeeds' if loaded else 'fails'}"
    assert "Traceback" not in out + err and "internal error" not in err, err
    COUNTS["cli"]["examples"] += 1
    COUNTS["cli"][f"exit {rc}"] += 1


# ------------------------------------------------------------------------------------ render fuzz

RENDER_SIZE = (16, 16)
SILLY = [0.0, -1.0, -10.0, 1e-30, 1e30, -1e30, 1e-6, 0.5, 10.0, 10.25, 1000.0]
# constants (-D): radii, scale depth, Rayleigh/Mie; SAMPLES <= 200 (llvmpipe runs the shader loops
# for real: 1000 samples per vertex and per pixel is seconds per frame); tessellation stays modest
RENDER_DEFINES = {
    "INNER": st.sampled_from(SILLY), "OUTER": st.sampled_from(SILLY), "SCALE_DEPTH": st.sampled_from(SILLY),
    "KR": st.sampled_from(SILLY), "KM": st.sampled_from(SILLY),
    "SAMPLES": st.sampled_from([0, 1, 2, 3, 10, 200, -1, -1000]),
    "EARTH_SLICES": st.sampled_from([3, 4, 7, 96, 256, 4097, 99999999999]),  # the last two: refused at load
    "EARTH_STACKS": st.sampled_from([2, 3, 64, 200]),
    "SKY_SLICES": st.sampled_from([3, 5, 96]), "SKY_STACKS": st.sampled_from([2, 3, 64]),
}
VEC = st.tuples(*[st.sampled_from([0.0, -1e30, 1e30, 1e-20, -10.0, 10.0, 10.1, 30.0])] * 3)


def _set(text: str, pattern: str, repl: str, count: int = 0) -> str:
    new, n = re.subn(pattern, repl, text, count=count)
    assert n, pattern
    return new


@fuzz_settings(RENDER_EXAMPLES)
@given(data=st.data())
def test_render_of_silly_numbers_renders_or_raises_nauscat_error(workspace, runtime_factory, gl_ctx, data):
    base = workspace / "projects" / "earth-from-space"
    text = (base / "unity.xml").read_text()
    fov = data.draw(st.sampled_from([0.1, 0.5, 1.0, 45.0, 120.0, 178.0, 179.0, 180.0]), "FOV")
    text = _set(text, r'<FOV value="[^"]*"', f'<FOV value="{fov!r}"')
    # mostly projections that can render; a quarter degenerate ones, which must be refused
    near, far = data.draw(st.one_of(
        st.sampled_from([(0.1, 200.0), (1e-30, 200.0), (1e-30, 1e30), (0.1, 0.10001), (1e-6, 1e6)]),
        st.sampled_from([(0.1, 200.0), (1e-3, 1e3), (5.0, 50.0)]),
        st.sampled_from([(0.1, 200.0), (1e-30, 1e30)]),
        st.sampled_from([(0.0, 200.0), (1.0, 1.0), (10.0, 1.0), (-1.0, 1e30)])), "NEAR, FAR")
    text = _set(text, r'<NEAR value="[^"]*"', f'<NEAR value="{near!r}"')
    text = _set(text, r'<FAR value="[^"]*"', f'<FAR value="{far!r}"')
    # at the planet's centre, inside it, on the surface, in the atmosphere, far away, or silly
    pos = data.draw(st.one_of(st.sampled_from([(0.0, 0.0, 0.0), (0.0, 0.0, 5.0), (0.0, 0.0, 10.0), (0.0, 0.0, 10.1),
                                               (0.0, 0.0, 1e6)]), VEC), "POSITION")
    text = _set(text, r'<POSITION x="[^"]*" y="[^"]*" z="[^"]*"',
                '<POSITION x="{!r}" y="{!r}" z="{!r}"'.format(*pos))
    # the Globe and Close cameras look at a point: never the camera's own position (that is refused,
    # rightly, and would hide the rest of the example)
    for look in re.findall(r'<LOOK_AT_POINT x="([^"]*)" y="([^"]*)" z="([^"]*)"', text):
        if tuple(float(v) for v in look) == pos:
            text = text.replace('<LOOK_AT_POINT x="{}" y="{}" z="{}"'.format(*look),
                                '<LOOK_AT_POINT x="{!r}" y="{!r}" z="{!r}"'.format(pos[0] + 1.0, pos[1], pos[2]))
    sun = data.draw(st.one_of(st.just((0.0, 0.0, 0.0)), VEC), "DIRECTION")
    text = _set(text, r'<DIRECTION x="[^"]*" y="[^"]*" z="[^"]*"',
                '<DIRECTION x="{!r}" y="{!r}" z="{!r}"'.format(*sun))
    esun = data.draw(st.sampled_from([0.0, -15.0, 15.0, 1e30]), "fESun")
    text = _set(text, r'name="fESun" data="FLOAT" value="[^"]*"', f'name="fESun" data="FLOAT" value="{esun!r}"')
    g = data.draw(st.sampled_from([-1.0, -0.99, 0.0, 1.0, 1e30]), "g")
    text = _set(text, r'name="g" data="FLOAT" value="[^"]*"', f'name="g" data="FLOAT" value="{g!r}"')
    defines = {k: float(data.draw(s, k)) for k, s in RENDER_DEFINES.items() if data.draw(st.booleans(), "set " + k)}
    pipeline = data.draw(st.sampled_from(["globe", "close", "limb"]), "pipeline")
    frames = data.draw(st.integers(1, 2), "frames")
    path = base / "fuzz-render.xml"
    path.write_text(text)
    outcome = "rendered"
    try:
        with time_limit(60):
            project = nauscat.load(str(path), defines=defines)
            rt = runtime_factory(project, size=RENDER_SIZE, pipeline=pipeline)
            try:
                rt.render(frames)
                image = rt.read()
                assert image.shape == (RENDER_SIZE[1], RENDER_SIZE[0], 4) and image.dtype.name == "uint8"
            finally:
                rt.release()
    except NauscatError as exc:
        outcome = type(exc).__name__
        assert exc.diagnostics
        first = (exc.errors or exc.diagnostics)[0].message
        COUNTS["render-refusals"][re.sub(r"-?\d[\d.e+-]*", "N", first)[:70]] += 1
    finally:
        path.unlink()
    assert gl_ctx.error == "GL_NO_ERROR"
    COUNTS["render"]["examples"] += 1
    COUNTS["render"][outcome] += 1


# ------------------------------------------------------------------------ bugs found by fuzzing
# Each of these was found by the properties above (or by probing what they drew) as a traceback, an
# unlocated error or a runaway read/allocation; they were strict xfails until fixed in nauscat/ and now
# pin the fixes. The strategies above draw the same inputs too, except /dev/zero (a regression there
# would read without end in-process, so it is tried only here, in a memory-limited child process).

def _unity(ws: Path, old: str, new: str, name: str = "bug.xml") -> Path:
    base = ws / "projects" / "earth-from-space"
    text = (base / "unity.xml").read_text()
    assert old in text
    path = base / name
    path.write_text(text.replace(old, new, 1))
    return path


def _expect_located_refusal(path: Path, ws: Path, **kw) -> NauscatError:
    try:
        result = checked_load(path, ws, **kw)
    finally:
        path.unlink()
    assert isinstance(result, NauscatError), "expected the load to be refused"
    return result


# was: ValueError from values.parse_int (Python's 4300-digit int limit), reached through loader.number
@pytest.mark.parametrize("old,new", [
    ('SLICES="EARTH_SLICES"', 'SLICES="' + "9" * 5000 + '"'),
    ('width="512"', 'width="' + "9" * 5000 + '"'),
], ids=["sphere-SLICES", "project-width"])
def test_integer_attribute_with_5000_digits_is_a_located_error(workspace, old, new):
    _expect_located_refusal(_unity(workspace, old, new), workspace)


# was: ValueError from xmlread._Tokenizer._decode (int() of a > 4300-digit character reference)
def test_character_reference_with_5000_digits_is_read_or_a_located_error(workspace):
    path = _unity(workspace, 'name="Earth from space (Unity port)"', 'name="&#' + "9" * 5000 + ';"')
    try:
        checked_load(path, workspace)  # U+FFFD (as for &#x110000;) or a located error: both are fine
    finally:
        path.unlink()


# was: UnicodeError from xmlread._decode, which caught only LookupError
@pytest.mark.parametrize("encoding", ["idna", "undefined"])
def test_declared_encoding_that_cannot_decode_is_handled(workspace, encoding):
    path = _unity(workspace, '<?xml version="1.0" ?>', f'<?xml version="1.0" encoding="{encoding}"?>')
    try:
        checked_load(path, workspace)  # read as UTF-8 (as for an unknown encoding) or a located error
    finally:
        path.unlink()


# was: AttributeError (None.group) in xmlread._Tokenizer._element, called by _read_with_lxml for a name
# lxml accepts (a non-ASCII letter first) but the ASCII-only _NAME does not match
@pytest.mark.parametrize("text", ['<project name="x"><\u00c0x /></project>', '<\u00c0project name="x" />'],
                         ids=["child", "root"])
def test_tag_name_starting_with_a_non_ascii_letter_is_a_located_error(workspace, text):
    path = workspace / "projects" / "demo" / "bug-name.xml"
    path.write_text(text + "\n", encoding="utf-8")
    _expect_located_refusal(path, workspace)


# was: NotADirectoryError from os.listdir in loader.load_scene
def test_scene_folder_that_is_a_file_is_a_located_error(workspace):
    path = _unity(workspace, '<scene name="Earth">', '<scene name="Earth"><folder name="unity.mlib" />')
    _expect_located_refusal(path, workspace)


# was: an error without a location ('expected a file, found a directory'), from xmlread.read_file
@pytest.mark.parametrize("name", [".", ".."])
def test_material_library_that_is_a_directory_is_a_located_error(workspace, name):
    path = _unity(workspace, 'filename="unity.mlib"', f'filename="{name}"')
    exc = _expect_located_refusal(path, workspace)
    assert any("directory" in d.message for d in exc.errors)


_CHILD_LIMITS = """
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, (1 << 31, 1 << 31))  # 2 GiB: a runaway allocation fails fast
"""


def _run_child(code: str, timeout: float = 60) -> str:
    proc = subprocess.run([sys.executable, "-c", _CHILD_LIMITS + code], capture_output=True, text=True,
                          timeout=timeout, cwd=REPO)
    lines = proc.stdout.strip().splitlines()
    return lines[-1] if lines else f"no output (exit {proc.returncode}): {proc.stderr[-500:]}"


# was: xmlread.read_file read a device (getsize() is 0) without bound: MemoryError, or all of memory
def test_material_library_that_is_a_device_is_a_located_error(workspace):
    path = _unity(workspace, 'filename="unity.mlib"', 'filename="/dev/zero"', "bug-dev.xml")
    try:
        result = _run_child(f"""
import nauscat
try:
    nauscat.load({str(path)!r})
    print("loaded")
except nauscat.NauscatError as exc:
    print("refused" if all(d.location and d.location.line_col[0] >= 1 for d in exc.errors) else "unlocated")
except BaseException as exc:
    print("exception " + type(exc).__name__)
""")
    finally:
        path.unlink()
    assert result == "refused", result


# was: no upper bound on SPHERE SLICES/STACKS; the runtime's sphere() raised numpy's MemoryError
def test_unbounded_sphere_tessellation_is_refused():
    result = _run_child("""
import nauscat
from nauscat.render.execution.runtime import Runtime
try:
    project = nauscat.load("projects/earth-from-space/unity.xml", defines={"EARTH_SLICES": 99999999999})
    rt = Runtime(project, size=(16, 16))
    rt.render(1)
    print("rendered")
except nauscat.NauscatError as exc:
    print("refused")
except BaseException as exc:
    print("exception " + type(exc).__name__)
""")
    assert result == "refused", result


# was: numpy LinAlgError / ZeroDivisionError from render/transforms.py (perspective, ortho, CameraMatrices)
@pytest.mark.parametrize("old,new", [
    ('<NEAR value="0.1" />', '<NEAR value="0" />'),
    ('<NEAR value="0.1" />', '<NEAR value="200" />'),
    ('<TYPE value="PERSPECTIVE" />', '<TYPE value="ORTHO" /><LEFT value="1" /><RIGHT value="1" />'),
], ids=["perspective-NEAR-0", "perspective-NEAR-eq-FAR", "ortho-LEFT-eq-RIGHT"])
def test_degenerate_camera_projection_is_a_nauscat_error(workspace, runtime_factory, gl_ctx, old, new):
    path = _unity(workspace, old, new)
    try:
        with pytest.raises(NauscatError):
            project = nauscat.load(str(path))  # refused here, located at the camera, is best
            runtime_factory(project, size=RENDER_SIZE).render(1)
    finally:
        path.unlink()
    assert gl_ctx.error == "GL_NO_ERROR"
