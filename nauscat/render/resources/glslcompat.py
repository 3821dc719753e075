"""`--glsl-compat`: the smallest rewrites that let shaders written against NVIDIA's permissive GLSL
compiler build on a strict one (Mesa's), each reported as a located warning. Off by default: without
it such a shader is refused with the compiler's or linker's located message.

Three rewrites, on a program's expanded stage sources (`shaders.Source`), before compiling:
1. a C-style initialiser (`= { ... }`) in a shader older than GLSL 4.20: `#extension
   GL_ARB_shading_language_420pack : enable` after its `#version` (NVIDIA accepts the syntax without);
2. a uniform one stage declares `vec3` and another `vec4` (a linker error by the GLSL spec, accepted by
   NVIDIA when one stage does not use it): the vec3 declaration becomes vec4 and that stage's uses of
   the name read `.xyz` of it (the value Nau3D gives, a VEC4 such as a light's DIRECTION, is unchanged;
   only a declaration that names one variable is rewritten);
3. `#version 460` on a driver whose GLSL stops below 4.60, when the stage uses none of 4.60's additions
   (gl_BaseVertex, gl_BaseInstance, gl_DrawID, the shader group votes, the atomic counter operations,
   SPIR-V): the driver's own highest version instead.
Every rewrite keeps the line numbering (the one added line has its entry in the stage's line table),
so compiler messages still point at the user's lines."""
from __future__ import annotations

import re

from ...errors import Diagnostic, Location
from .shaders import Source

_COMMENT = re.compile(r"//[^\n]*|/\*.*?(?:\*/|$)", re.S)
_VERSION = re.compile(r"^\s*#\s*version\s+(\d+)(\s+\w+)?", re.M)
_C_INIT = re.compile(r"=\s*\{")
_UNIFORM = re.compile(r"\buniform\s+(?:(?:highp|mediump|lowp)\s+)?(vec3|vec4)\s+([^;{}]+);")
# what GLSL 4.60 adds over 4.50 (the GLSL 4.60 specification's changes section)
GLSL_460_ONLY = ("gl_BaseVertex", "gl_BaseInstance", "gl_DrawID", "anyInvocation", "allInvocations",
                 "allInvocationsEqual", "atomicCounterAdd", "atomicCounterSubtract", "atomicCounterMin",
                 "atomicCounterMax", "atomicCounterAnd", "atomicCounterOr", "atomicCounterXor",
                 "atomicCounterExchange", "atomicCounterCompSwap", "GL_ARB_gl_spirv")
PACK = "#extension GL_ARB_shading_language_420pack : enable"
STAGE_WORDS = {"vs": "vertex shader", "tc": "tessellation control shader", "te": "tessellation evaluation shader",
               "gs": "geometry shader", "ps": "fragment shader", "cs": "compute shader"}


def _blank(text: str) -> str:
    """Comments replaced by spaces, newlines kept: offsets stay where they were."""
    return _COMMENT.sub(lambda mt: re.sub(r"[^\n]", " ", mt.group(0)), text)


def _where(src: Source, offset: int) -> Location:
    number = src.text.count("\n", 0, offset) + 1
    col = offset - (src.text.rfind("\n", 0, offset) + 1) + 1
    path, line = src.origin_of(number)
    return Location.at(path, line, col)


def _note(message: str, loc: Location) -> Diagnostic:
    return Diagnostic("warning", f"--glsl-compat: {message}", loc)


def enable_420pack(src: Source) -> Diagnostic | None:
    """Rewrite 1 on one stage; the text changes in place."""
    version = _VERSION.search(src.text)
    if version is None or int(version.group(1)) >= 420 or "GL_ARB_shading_language_420pack" in src.text:
        return None
    init = _C_INIT.search(_blank(src.text))
    if init is None:
        return None
    loc = _where(src, init.start())
    # one line after #version: the compiler's own numbering restarts at the #line marker that follows,
    # nauscat's line table gets the #version line's entry for it
    src.text = src.text[:version.end()] + src.text[version.end():].replace("\n", f"\n{PACK}\n", 1)
    if src.table:
        line = src.text.count("\n", 0, version.start()) + 1
        src.table.insert(line, src.table[line - 1])
    return _note(f"a C-style initialiser needs GL_ARB_shading_language_420pack in a #version {version.group(1)} "
                 f"shader (NVIDIA's compiler accepts it without): enabled it ('{PACK}' after #version)", loc)


def lower_460(src: Source, highest: int) -> Diagnostic | None:
    """Rewrite 3 on one stage: `highest` is the driver's GLSL version (e.g. 450)."""
    version = _VERSION.search(src.text)
    if version is None or int(version.group(1)) != 460 or highest >= 460:
        return None
    used = [w for w in GLSL_460_ONLY if re.search(r"\b" + w + r"\b", _blank(src.text))]
    if used:
        return None
    loc = _where(src, version.start(1))
    src.text = src.text[:version.start(1)] + str(highest) + src.text[version.end(1):]
    return _note(f"#version 460 lowered to {highest}, this driver's highest: the shader uses none of GLSL 4.60's "
                 f"additions ({', '.join(GLSL_460_ONLY[:3])}, ...)", loc)


def _vec_uniforms(src: Source) -> dict[str, tuple[str, int, bool]]:
    """Global vec3/vec4 uniforms: name -> (type, offset of the type word, alone in its declaration)."""
    text, found, depth = _blank(src.text), {}, 0
    for mt in _UNIFORM.finditer(text):
        depth = text.count("{", 0, mt.start()) - text.count("}", 0, mt.start())
        if depth:
            continue
        names = [re.match(r"\s*(\w+)", part).group(1) for part in mt.group(2).split(",") if part.strip()]
        for name in names:
            found[name] = (mt.group(1), mt.start(1), len(names) == 1 and "[" not in mt.group(2))
    return found


def reconcile_vec3_vec4(sources: dict[str, Source]) -> list[Diagnostic]:
    """Rewrite 2 across a program's stages; the texts change in place."""
    declared = {stage: _vec_uniforms(src) for stage, src in sources.items()}
    notes = []
    names = {n for d in declared.values() for n in d}
    for name in sorted(names):
        types = {stage: d[name] for stage, d in declared.items() if name in d}
        if {t for t, _o, _a in types.values()} != {"vec3", "vec4"}:
            continue
        wide = next(s for s, (t, _o, _a) in types.items() if t == "vec4")
        for stage, (type_, offset, alone) in types.items():
            if type_ != "vec3" or not alone:
                continue
            src = sources[stage]
            loc, other = _where(src, offset), _where(sources[wide], types[wide][1])
            decl_end = src.text.index(";", offset)
            head, tail = src.text[:offset] + "vec4" + src.text[offset + 4:decl_end], src.text[decl_end:]
            blanked = _blank(tail)
            pieces, last = [], 0
            for use in re.finditer(r"\b" + re.escape(name) + r"\b", blanked):
                pieces += [tail[last:use.end()], ".xyz"]
                last = use.end()
            src.text = head + "".join(pieces) + tail[last:]
            notes.append(_note(f"uniform `{name}` is vec3 here and vec4 in the {STAGE_WORDS.get(wide, wide)} ({other}), which a strict "
                               "linker refuses: declared vec4 here, its uses read .xyz", loc))
    return notes


def apply(sources: dict[str, Source], highest: int) -> list[Diagnostic]:
    """Every rewrite on a program's stages (changed in place); one warning per rewrite."""
    notes = []
    for src in sources.values():
        for rewrite in (enable_420pack(src), lower_460(src, highest)):
            if rewrite is not None:
                notes.append(rewrite)
    return notes + reconcile_vec3_vec4(sources)


def driver_glsl(info: dict) -> int:
    """The driver's highest GLSL version: from OpenGL 3.3 on it is the GL version (4.5: GLSL 4.50)."""
    major, minor = int(info.get("GL_MAJOR_VERSION", 3)), int(info.get("GL_MINOR_VERSION", 3))
    return max(330, major * 100 + minor * 10)
