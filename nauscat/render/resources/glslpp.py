"""A bound on GLSL macro expansion, checked before the driver sees a shader.

A few hundred bytes of nested `#define`s can expand to gigabytes (each level doubling the last), and a
driver's preprocessor then exhausts memory or crashes. nauscat expands every macro of a stage itself —
object-like and function-like, with rescanning and without re-expanding a macro inside itself, as the
C preprocessor does — counting the tokens it produces, and refuses the shader, located at the line,
as soon as the count passes the budget. Conditional blocks are all taken as active, so the count only
ever over-estimates. The driver still compiles the original text: this is a check, not a rewrite.

The result is cached by the source's hash (and the budget): every Runtime of the same project checks
the same stages, and a Bruneton Runtime's check costs ~120 ms on llvmpipe's machines."""
from __future__ import annotations

import hashlib
import re
from collections import OrderedDict

from ...errors import Location, ShaderError

# tokens a stage may expand to: generous for real shaders (the scattering ports expand to < 20 000)
MAX_TOKENS = 1_000_000
_TOKEN = re.compile(r"[A-Za-z_]\w*|\d[\w.]*|\S")
_DIRECTIVE = re.compile(r"^\s*#\s*(\w+)\s*(.*)$")
_DEFINE = re.compile(r"([A-Za-z_]\w*)(\(([^)]*)\))?\s*(.*)$")


class _Budget(Exception):
    pass


def _strip_comments(text: str) -> str:
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


class Expander:
    def __init__(self, limit: int = MAX_TOKENS):
        self.macros: dict[str, tuple[list[str] | None, list[str]]] = {}
        self.limit = limit
        self.count = 0
        self._memo: dict[tuple[str, frozenset], list[str]] = {}  # object-like expansions, per line

    def define(self, rest: str) -> None:
        m = _DEFINE.match(rest)
        if not m:
            return
        params = [p.strip() for p in m.group(3).split(",")] if m.group(2) is not None else None
        self.macros[m.group(1)] = (params if params != [""] else [], _TOKEN.findall(m.group(4)))

    def expand(self, tokens: list[str], active: frozenset = frozenset()) -> list[str]:
        out: list[str] = []
        i = 0
        while i < len(tokens):
            tok = tokens[i]
            macro = self.macros.get(tok)
            if macro is None or tok in active:
                out.append(tok)
                self._spend(1)
                i += 1
                continue
            params, body = macro
            if params is None:
                key = (tok, active)
                done = self._memo.get(key)
                if done is None:
                    done = self._memo[key] = self.expand(body, active | {tok})
                else:
                    self._spend(len(done))
                out += done
                i += 1
                continue
            if i + 1 >= len(tokens) or tokens[i + 1] != "(":
                out.append(tok)
                self._spend(1)
                i += 1
                continue
            args, i = self._arguments(tokens, i + 2)
            expanded = [self.expand(a, active) for a in args]
            bound = dict(zip(params, expanded))
            substituted: list[str] = []
            for t in body:
                substituted += bound.get(t, [t])
                if len(substituted) > self.limit:
                    raise _Budget
            out += self.expand(substituted, active | {tok})
        return out

    @staticmethod
    def _arguments(tokens: list[str], i: int) -> tuple[list[list[str]], int]:
        args, current, depth = [], [], 0
        while i < len(tokens):
            t = tokens[i]
            i += 1
            if t == "(":
                depth += 1
            elif t == ")":
                if depth == 0:
                    args.append(current)
                    return args, i
                depth -= 1
            elif t == "," and depth == 0:
                args.append(current)
                current = []
                continue
            current.append(t)
        args.append(current)
        return args, i

    def _spend(self, n: int) -> None:
        self.count += n
        if self.count > self.limit:
            raise _Budget


CACHE_SIZE = 512  # stages remembered (a digest and two ints each)
_checked: OrderedDict[bytes, tuple[int, int]] = OrderedDict()  # digest -> (tokens, failing line or 0)
cache_stats = {"hits": 0, "misses": 0}


def check_expansion(text: str, where: str, line_of, limit: int = MAX_TOKENS) -> int:
    """Expand every macro of `text` (a stage's source after #include expansion) and return the tokens
    it makes; raise ShaderError at the line past which the budget is exceeded. `line_of(n)` maps a
    line number of `text` to (file, line) for the message. A source checked before (the same text and
    budget, by its SHA-256) is answered from the cache, its refusal included."""
    key = hashlib.sha256(b"%d\0" % limit + text.encode("utf-8", "surrogatepass")).digest()
    result = _checked.get(key)
    if result is None:
        cache_stats["misses"] += 1
        result = _checked[key] = _expand(text, limit)
        if len(_checked) > CACHE_SIZE:
            _checked.popitem(last=False)
    else:
        cache_stats["hits"] += 1
        _checked.move_to_end(key)
    count, failed = result
    if failed:
        path, local = line_of(failed)
        raise ShaderError(f"{where}: its macros expand to more than {limit} tokens (a macro bomb?): nauscat "
                          "refuses it before the GL driver's preprocessor would exhaust memory",
                          Location.at(path, local))
    return count


def _expand(text: str, limit: int) -> tuple[int, int]:
    """(tokens made, 0), or (budget, the line past which it is exceeded)."""
    ex = Expander(limit)
    lines = _strip_comments(text).split("\n")
    number = 0
    try:
        for number, line in enumerate(lines, start=1):
            d = _DIRECTIVE.match(line)
            if d:
                ex._memo.clear()  # a definition changes what names expand to
                if d.group(1) == "define":
                    ex.define(d.group(2))
                elif d.group(1) == "undef":
                    ex.macros.pop(d.group(2).strip(), None)
                continue
            ex.expand(_TOKEN.findall(line))
    except (_Budget, RecursionError):
        return limit, max(number, 1)
    return ex.count, 0
