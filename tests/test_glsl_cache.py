"""The GLSL macro-expansion check is cached by the source's hash (issue 27 part 4): a second Runtime of
the same project does not expand its stages again, and a refusal comes back from the cache located as
the first time."""
from __future__ import annotations

import pytest

from nauscat.errors import ShaderError
from nauscat.render.resources import glslpp

SOURCE = "#version 330\n#define TWICE(x) (x + x)\n#define FOUR(x) TWICE(TWICE(x))\nfloat f = FOUR(1.0);\n"
BOMB = "#define A x x\n" + "".join(f"#define {b} {a} {a}\n" for a, b in zip("ABCDEFGHIJKLMNOPQRSTUVW", "BCDEFGHIJKLMNOPQRSTUVWX")) + "X\n"


def _line_of(n):
    return "s.frag", n


def test_a_source_checked_twice_is_expanded_once_and_counts_the_same():
    text = SOURCE + f"// {id(object())}\n"  # a source this process has not checked yet
    before = dict(glslpp.cache_stats)
    first = glslpp.check_expansion(text, "shader", _line_of)
    second = glslpp.check_expansion(text, "shader", _line_of)
    assert first == second > 0
    assert glslpp.cache_stats["misses"] == before["misses"] + 1
    assert glslpp.cache_stats["hits"] == before["hits"] + 1
    glslpp.check_expansion(text + "float g = 2.0;\n", "shader", _line_of)  # another source: checked again
    assert glslpp.cache_stats["misses"] == before["misses"] + 2


def test_a_refusal_is_cached_with_its_location():
    messages = []
    for _ in range(2):
        with pytest.raises(ShaderError) as info:
            glslpp.check_expansion(BOMB, "shader 'bomb' (fragment)", _line_of, limit=100_000)
        messages.append(str(info.value))
    assert messages[0] == messages[1]
    assert "s.frag:25:" in messages[0] and "macro bomb" in messages[0]
    # the budget is part of the key: the same text under a larger budget is checked anew
    assert glslpp.check_expansion(SOURCE, "shader", _line_of, limit=10_000) == glslpp.check_expansion(
        SOURCE, "shader", _line_of)
