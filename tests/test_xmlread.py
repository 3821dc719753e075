"""The lexical floor: the TinyXML-tolerant tokenizer, the lxml path, their agreement, error positions,
refusal of DTDs/entities, strict mode, and TinyXML-style number reading (nau3d-format.md §2)."""
from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

import nauscat
from nauscat.errors import LoadError
from nauscat.project import xmlread
from nauscat.project.values import ValueProblem, parse_bool, parse_float, parse_int
from nauscat.project.xmlread import read_bytes, read_file

PATH = "/virtual/mem.xml"


# ------------------------------------------------------------------------------------------ helpers

def pos(text: str, needle: str, delta: int = 0, start: int = 0) -> tuple[int, int]:
    """1-based (line, column) of the first character of `needle` (shifted by `delta`) in `text`."""
    i = text.index(needle, start) + delta
    line = text.count("\n", 0, i) + 1
    col = i - (text.rfind("\n", 0, i) + 1) + 1
    return line, col


def tag_pos(text: str, tag: str, start: int = 0) -> tuple[int, int]:
    """Where a Node for `<tag` is located: on the tag name, just after '<'."""
    return pos(text, "<" + tag, delta=1, start=start)


def tolerant(text: str) -> xmlread.Node:
    return read_bytes(text.encode("utf-8"), PATH, force_tolerant=True)


def default(text: str, **kw) -> xmlread.Node:
    return read_bytes(text.encode("utf-8"), PATH, **kw)


def single_error(raw: bytes | str, **kw):
    if isinstance(raw, str):
        raw = raw.encode("utf-8")
    with pytest.raises(LoadError) as info:
        read_bytes(raw, PATH, **kw)
    exc = info.value
    assert len(exc.diagnostics) == 1, exc.format()
    d = exc.diagnostics[0]
    assert d.severity == "error"
    assert d.location is not None and d.location.path == PATH
    return d


def tree(node: xmlread.Node):
    """Tag/attribute structure without positions."""
    return (node.tag, dict(node.attrs), [tree(c) for c in node.children])


# ------------------------------------------------------------------------- tolerant reading rules

def test_unquoted_values_and_spaces_around_equals():
    lines = [
        '<camera name=Cam>',
        '  <LOOK_AT_POINT x = 0 y=0   z= -1.5 />',
        '  <FOV value=60/>',
        "  <NEAR value='0.5'/>",
        '</camera>',
    ]
    text = "\n".join(lines)
    root = default(text)  # lxml refuses it; the tolerant reader takes over
    assert root.tag == "camera" and root.attrs == {"name": "Cam"}
    look, fov, near = root.children
    assert look.tag == "LOOK_AT_POINT"
    assert look.attrs == {"x": "0", "y": "0", "z": "-1.5"}
    assert look.attr_loc("x").line_col == pos(text, "x = 0")
    assert look.attr_loc("z").line_col == pos(text, "z= -1.5")
    # an unquoted value stops at '/', so FOV is self-closed and NEAR is its sibling
    assert fov.attrs == {"value": "60"} and fov.children == []
    assert near.attrs == {"value": "0.5"}
    assert look.loc.line_col == tag_pos(text, "LOOK_AT_POINT")
    assert near.loc.line_col == (4, 4)


def test_attribute_without_value_is_empty():
    root = tolerant('<texture name="t" mipmap/>')
    assert root.attrs == {"name": "t", "mipmap": ""}


def test_odd_comments_are_skipped():
    lines = [
        '<materialLib name="L">',
        '  <!------- Prime COUNTERS ------------->',
        '  <!-- a comment -- with double dashes -- inside -->',
        '  <values>',
        '    <!--valueof uniform="old" type="CAMERA" component="FOV" /-->',
        '    <valueof uniform="new" type="CAMERA" component="FOV"/>',
        '    <!--<valueof uniform="older" type="CAMERA" component="NEAR"/>-->',
        '  </values>',
        '  <!---->',
        '  <shaders/>',
        '</materialLib>',
    ]
    text = "\n".join(lines)
    root = default(text)
    assert [c.tag for c in root.children] == ["values", "shaders"]
    values = root.children[0]
    assert len(values.children) == 1
    vo = values.children[0]
    assert vo.attrs["uniform"] == "new"
    assert vo.loc.line_col == (6, 6)
    assert root.children[1].loc.line_col == (10, 4)


def test_blank_lines_and_text_before_xml_declaration():
    text = '\n\n   \n<?xml version="1.0" ?>\n<project name="x">\n <assets/>\n</project>\n'
    for root in (default(text), tolerant(text)):
        assert root.tag == "project"
        assert root.loc.line_col == (5, 2)
        assert root.children[0].loc.line_col == (6, 3)
    text2 = 'stray words before anything\n<?xml version="1.0"?>\n<project name="y"/>\n'
    root = default(text2)
    assert root.tag == "project" and root.attrs == {"name": "y"}
    assert root.loc.line_col == (3, 2)


def test_commas_between_attributes():
    text = '<c><AMBIENT r="0.2", g="0.3",b="0.4" , a="1"/><material dimX=256, dimY=256/></c>'
    amb, mat = tolerant(text).children
    assert amb.attrs == {"r": "0.2", "g": "0.3", "b": "0.4", "a": "1"}
    assert amb.attr_offsets["g"] == text.index('g="0.3"')
    # an unquoted value keeps its trailing comma, exactly as TinyXML stores it ("256,")
    assert mat.attrs == {"dimX": "256,", "dimY": "256"}
    assert parse_int(mat.attrs["dimX"], {}) == 256


def test_entities_and_character_references_are_decoded():
    text = ('<a v="&lt;&gt;&amp;&quot;&apos;" n="&#65;&#x42;&#x263a;&#9731;" '
            'once="&amp;lt;" plain="a &amp; b"/>')
    expected = {"v": "<>&\"'", "n": "AB\u263a\u2603", "once": "&lt;", "plain": "a & b"}
    assert tolerant(text).attrs == expected
    assert default(text).attrs == expected  # the lxml path agrees


def test_closing_tag_closes_unbalanced_nesting_like_tinyxml():
    lines = [
        '<project name="p">',
        ' <assets>',
        '  <scenes>',
        '   <scene name="s">',
        ' </assets>',  # closes scene, scenes and assets
        ' <pipelines/>',
        '</project>',
    ]
    text = "\n".join(lines)
    root = default(text)
    assert [c.tag for c in root.children] == ["assets", "pipelines"]
    assets = root.children[0]
    assert [c.tag for c in assets.children] == ["scenes"]
    assert [c.tag for c in assets.children[0].children] == ["scene"]
    assert root.children[1].loc.line_col == (6, 3)
    # the innermost element with the name is the one closed
    r2 = tolerant("<a><b><b><c></b><d/></b><e/></a>")
    assert tree(r2) == ("a", {}, [("b", {}, [("b", {}, [("c", {}, [])]), ("d", {}, [])]), ("e", {}, [])])


def test_text_after_the_root_element_is_ignored():
    root = tolerant('<project name="a"/>\n<project name="b"/>\ntrailing < junk')
    assert root.attrs == {"name": "a"}


def test_text_content_and_cdata_are_ignored():
    text = '<a>some text<![CDATA[ <b x="1"/> ]]><?pi <b/> ?><c/></a>'
    for root in (tolerant(text), default(text)):
        assert [c.tag for c in root.children] == ["c"]
        assert root.children[0].offset == text.index("<c/>") + 1


# ------------------------------------------------------------------- lxml path == tolerant path

WELL_FORMED = [
    '<?xml version="1.0"?>\n<!-- <fake/> -->\n<project name="p" width="640">\n'
    '  <assets>\n    <!-- note: <scene name="ghost"/> -->\n'
    '    <scenes><scene name="s" param="UNITIZE"><geometry name="g" type="BOX"/></scene></scenes>\n'
    '  </assets>\n  <?pi <x/> ?>\n  <pipelines>\n    <pipeline name="a&amp;b"><pass name="x"/></pipeline>\n'
    '  </pipelines>\n</project>\n',
    '<a>\r\n  <b\r\n     v="1"\r\n     w=\'2\'/>\r\n  <![CDATA[<b v="9"/>]]>\r\n  <c v="&#x41;"/>\r\n</a>\r\n',
    '\ufeff<root attr="\u00e9t\u00e9"><child k="&lt;tag&gt;"/><child k="second"/></root>',
    '\n\n<?xml version="1.0"?>\n<x><y/><y><z/></y></x>',
]


@pytest.mark.parametrize("text", WELL_FORMED)
def test_lxml_and_tolerant_paths_agree_on_well_formed_input(text, monkeypatch):
    raw = text.encode("utf-8")
    tol = read_bytes(raw, PATH, force_tolerant=True)
    with monkeypatch.context() as mp:
        # prove the default read really goes through lxml: the tolerant tokenizer must not be used
        def boom(self):
            raise AssertionError("the tolerant tokenizer was used on a well-formed file")

        mp.setattr(xmlread._Tokenizer, "parse", boom)
        via_lxml = read_bytes(raw, PATH)
    assert via_lxml.same_as(tol)
    assert tree(via_lxml) == tree(tol)


PATH_DISAGREEMENTS = {
    # XML attribute-value normalisation turns tab/newline into spaces on the lxml path only
    "whitespace-in-attribute-value": '<a v="1\n2\t3"><b/></a>',
    # the lxml path finds attribute offsets with a regex that also matches inside an earlier value
    "attribute-name-inside-earlier-value": '<a title=" v=x" v="y"><b/></a>',
    # namespace-qualified attribute names come back as {uri}name from lxml, raw from the tokenizer
    "namespaced-attribute": '<a xml:lang="en" v="1"><b/></a>',
}


@pytest.mark.parametrize("case", sorted(PATH_DISAGREEMENTS))
def test_paths_agree_on_tricky_well_formed_input(case):
    raw = PATH_DISAGREEMENTS[case].encode("utf-8")
    assert read_bytes(raw, PATH).same_as(read_bytes(raw, PATH, force_tolerant=True))


def test_declared_latin1_encoding_is_honoured_by_both_paths():
    raw = b'<?xml version="1.0" encoding="ISO-8859-1"?>\n<a v="Cam\xf5es"><b/></a>\n'
    assert read_bytes(raw, PATH).attrs == {"v": "Cam\u00f5es"}
    assert read_bytes(raw, PATH, force_tolerant=True).attrs == {"v": "Cam\u00f5es"}


def _corpus_dir() -> Path | None:
    env = os.environ.get("NAUSCAT_CORPUS")
    path = Path(env) if env else Path(__file__).resolve().parents[1].parent / "shared" / "nau3d-projects"
    return path if path.is_dir() else None


def _lxml_accepts(raw: bytes) -> bool:
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        etree.fromstring(raw.lstrip(), parser)
    except etree.XMLSyntaxError:
        return False
    return b"<!DOCTYPE" not in raw and b"<!ENTITY" not in raw


def test_lxml_and_tolerant_paths_agree_on_real_corpus_files(monkeypatch):
    corpus = _corpus_dir()
    if corpus is None:
        pytest.skip("the Nau3D corpus (shared/nau3d-projects or $NAUSCAT_CORPUS) is not available")
    compared = []
    for path in sorted(corpus.rglob("*")):
        if path.suffix.lower() not in (".xml", ".mlib", ".plib") or not path.is_file():
            continue
        raw = path.read_bytes()
        if not _lxml_accepts(raw):
            continue
        tol = read_bytes(raw, str(path), force_tolerant=True)
        with monkeypatch.context() as mp:
            mp.setattr(xmlread._Tokenizer, "parse", lambda self: pytest.fail(f"tokenizer used on {path}"))
            via_lxml = read_file(str(path))
        assert via_lxml.same_as(tol), path
        compared.append(path)
    # 15 of the corpus files are well-formed XML today
    assert len(compared) >= 10, compared


# ------------------------------------------------------------------------- errors with positions

def test_unclosed_comment():
    text = '<project name="p">\n  <assets>\n    <!-- forgotten\n  </assets>\n</project>\n'
    d = single_error(text)
    assert "comment" in d.message and "never closed" in d.message and "-->" in d.message
    assert d.location.line_col == pos(text, "<!--") == (3, 5)


def test_truncated_file_element_never_closed():
    text = '<project name="p">\n  <assets>\n    <scenes>\n      <scene name="s"/>\n'
    d = single_error(text)
    assert "<scenes>" in d.message and "never closed" in d.message and "truncated" in d.message
    assert d.location.line_col == tag_pos(text, "scenes") == (3, 6)


def test_truncated_inside_a_start_tag():
    text = '<project name="p">\n  <assets\n'
    d = single_error(text)
    assert "<assets>" in d.message and "never closed" in d.message
    assert d.location.line_col == pos(text, "<assets") == (2, 3)


def test_unmatched_closing_tag():
    text = '<project name="p">\n  <cameras>\n  </camera>\n  </cameras>\n</project>\n'
    d = single_error(text)
    assert "</camera>" in d.message and "does not match any open element" in d.message
    assert "<cameras>" in d.message  # names the innermost open element
    assert d.location.line_col == pos(text, "</camera>") == (3, 3)


def test_stray_less_than_junk():
    text = '<project name="p">\n  <assets>\n    if a < b then\n  </assets>\n</project>\n'
    d = single_error(text)
    assert "'<' must start an element" in d.message and "&lt;" in d.message
    assert d.location.line_col == pos(text, "< b") == (3, 10)


def test_attribute_value_with_unclosed_quote():
    text = '<project name="p">\n  <camera name="Cam>\n  </camera>\n</project>\n'
    d = single_error(text)
    assert "attribute 'name'" in d.message and "never closed" in d.message and '"' in d.message
    assert d.location.line_col == pos(text, '"Cam') == (2, 16)


def test_duplicate_attribute():
    text = '<project name="p">\n  <POSITION x="1" y="2" x="3"/>\n</project>\n'
    d = single_error(text)
    assert "attribute 'x' appears twice in <POSITION>" in d.message
    assert d.location.line_col == pos(text, 'x="3"') == (2, 25)


def test_undefined_entity():
    text = '<project name="p">\n  <scene name="a &foo; b"/>\n</project>\n'
    d = single_error(text)
    assert "undefined entity '&foo;'" in d.message
    assert d.location.line_col == pos(text, 'name="a &foo;') == (2, 10)


def test_nul_bytes():
    raw = b'<project name="p">\n  <assets/>\x00\x00\n</project>\n'
    d = single_error(raw)
    assert "NUL" in d.message
    assert d.location.line_col == (2, 12)


def test_binary_file_is_refused():
    raw = b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x01\x00"
    d = single_error(raw)
    assert "NUL" in d.message and "not an XML text file" in d.message
    assert d.location.line_col == (3, 1)


def test_binary_junk_without_nul():
    raw = b"\xff\xfe\xfd\xfc <\x01\x02\x03"
    d = single_error(raw)
    assert "'<' must start an element" in d.message
    assert d.location.line_col == (1, 6)  # four U+FFFD characters, a space, then '<'


@pytest.mark.parametrize("raw", [b"", b"   \n\n  ", b"<!-- only a comment -->\n", b'<?xml version="1.0"?>\n'],
                         ids=["empty", "blank", "comment-only", "declaration-only"])
def test_no_root_element(raw):
    d = single_error(raw)
    assert "no root element" in d.message
    assert d.location.line_col == (1, 1)


def test_read_file_reports_positions_from_disk(tmp_path):
    text = '<?xml version="1.0"?>\n<project name="p">\n  <assets>\n'
    path = tmp_path / "broken.xml"
    path.write_text(text)
    with pytest.raises(LoadError) as info:
        read_file(str(path))
    (d,) = info.value.diagnostics
    assert d.location.path == str(path)
    assert d.location.line_col == (3, 4)
    assert str(d).endswith(":3:4: error: " + d.message)


def test_read_file_missing_names_the_path(tmp_path):
    missing = tmp_path / "nope.xml"
    with pytest.raises(LoadError) as info:
        read_file(str(missing))
    assert str(missing) in info.value.errors[0].message


# ------------------------------------------------------------------------------------- security

def _billion_laughs() -> str:
    ents = ['  <!ENTITY lol "lol">']
    for i in range(1, 10):
        prev = "lol" if i == 1 else f"lol{i - 1}"
        ents.append(f'  <!ENTITY lol{i} "{("&" + prev + ";") * 10}">')
    return ('<?xml version="1.0"?>\n<!DOCTYPE lolz [\n' + "\n".join(ents) + "\n]>\n"
            '<project name="&lol9;">&lol9;</project>\n')


def _external_in_attribute(secret: Path) -> str:
    return ('<?xml version="1.0"?>\n<!DOCTYPE project [\n'
            f'  <!ENTITY xxe SYSTEM "file://{secret}">\n]>\n<project name="&xxe;"/>\n')


def _external_in_content(secret: Path) -> str:
    return ('<?xml version="1.0"?>\n<!DOCTYPE project [\n'
            f'  <!ENTITY xxe SYSTEM "file://{secret}">\n]>\n<project name="p">&xxe;</project>\n')


def _external_dtd(secret: Path) -> str:
    return f'<?xml version="1.0"?>\n<!DOCTYPE project SYSTEM "file://{secret}">\n<project name="p"/>\n'


ATTACKS = {
    "billion-laughs": lambda secret: _billion_laughs(),
    "external-entity-in-attribute": _external_in_attribute,
    "external-entity-in-content": _external_in_content,
    "external-dtd": _external_dtd,
}

def _attack_params():
    for attack in sorted(ATTACKS):
        for strict in (False, True):
            yield pytest.param(attack, strict, id=f"{attack}-{'strict' if strict else 'default'}")


@pytest.mark.parametrize("attack,strict", list(_attack_params()))
def test_dtd_and_entities_are_refused_without_expansion(attack, strict, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-MARKER")
    text = ATTACKS[attack](secret)
    path = tmp_path / "attack.xml"
    path.write_text(text)
    t0 = time.perf_counter()
    with pytest.raises(LoadError) as info:
        read_file(str(path), strict=strict)
    elapsed = time.perf_counter() - t0
    assert elapsed < 1.0
    exc = info.value
    (d,) = exc.errors
    assert "DTD" in d.message and "entit" in d.message.lower()
    assert d.location.path == str(path)
    assert d.location.line_col == pos(text, "<!DOCTYPE") == (2, 1)
    assert "TOP-SECRET-MARKER" not in exc.format()
    assert "lollollol" not in exc.format()


def test_project_load_refuses_dtd_fast(tmp_path):
    path = tmp_path / "laughs.xml"
    path.write_text(_billion_laughs())
    t0 = time.perf_counter()
    with pytest.raises(LoadError) as info:
        nauscat.load(str(path))
    assert time.perf_counter() - t0 < 1.0
    (d,) = info.value.errors
    assert "DTD" in d.message
    assert d.location.line_col == (2, 1)


def test_strict_accepts_doctype_word_inside_a_comment():
    text = '<!-- copy of <!DOCTYPE html> from somewhere -->\n<project name="p"/>\n'
    assert default(text).attrs == {"name": "p"}  # the tolerant default already accepts it
    assert default(text, strict=True).attrs == {"name": "p"}


# -------------------------------------------------------------------------------------- strict

def test_strict_refuses_tinyxml_style_file_with_line_number():
    text = '<?xml version="1.0"?>\n<project name="x">\n\t<assets>\n\t\t<camera name=Cam>\n</assets></project>\n'
    assert default(text).attrs == {"name": "x"}  # fine without --strict
    d = single_error(text, strict=True)
    assert "well-formed XML" in d.message
    assert d.location.line_col == pos(text, "Cam>") == (4, 16)
    assert str(d).startswith(f"{PATH}:4:16: error: not well-formed XML")


def test_strict_line_numbers_count_leading_blank_lines():
    text = '\n\n<?xml version="1.0"?>\n<project name="x">\n\t<assets>\n\t\t<camera name=Cam>\n</assets></project>\n'
    d = single_error(text, strict=True)
    assert "well-formed XML" in d.message
    assert d.location.line_col == pos(text, "Cam>") == (6, 16)


def test_strict_accepts_well_formed_file():
    text = '<?xml version="1.0"?>\n<project name="x"><assets/></project>\n'
    root = default(text, strict=True)
    assert root.tag == "project" and root.children[0].loc.line_col == tag_pos(text, "assets") == (2, 20)


# -------------------------------------------------------------------------- numbers by prefix

def test_int_prefix_reading():
    assert parse_int("256,", {}) == 256
    assert parse_int("0.5", {}) == 0
    assert parse_int("  42  ", {}) == 42
    assert parse_int("+7", {}) == 7
    assert parse_int("-3px", {}) == -3
    assert parse_int("1e3", {}) == 1  # %d stops at the 'e'


def test_float_prefix_reading():
    assert parse_float(".25", {}) == 0.25
    assert parse_float("-.5", {}) == -0.5
    assert parse_float("1.5e2xyz", {}) == 150.0
    assert parse_float("3.", {}) == 3.0
    assert parse_float("2e", {}) == 2.0
    assert parse_float(" 60 ", {}) == 60.0


def test_constant_lookup():
    consts = {"SM": 512.0, "PI": 3.14159}
    assert parse_float("SM", consts) == 512.0
    assert parse_int("SM", consts) == 512
    assert parse_float(" PI ", consts) == pytest.approx(3.14159)
    assert parse_int("PI", consts) == 3
    # a numeric prefix always wins over a constant of the same spelling
    assert parse_float("2x", {"2x": 9.0}) == 2.0
    # ".5" is not an integer for sscanf("%d"): it goes to the constant table
    assert parse_int(".5", {".5": 4.0}) == 4


@pytest.mark.parametrize("raw", ["true", "TRUE", "True", "yes", "YES", "1", " true "])
def test_bool_true_spellings(raw):
    assert parse_bool(raw) is True


@pytest.mark.parametrize("raw", ["false", "FALSE", "False", "no", "No", "0", "\tno\n"])
def test_bool_false_spellings(raw):
    assert parse_bool(raw) is False


def test_number_errors():
    with pytest.raises(ValueProblem, match=r"'abc' is not a number nor a defined constant$"):
        parse_float("abc", {})
    with pytest.raises(ValueProblem, match=r"defined constants: A, SM"):
        parse_float("abc", {"SM": 1.0, "A": 2.0})
    with pytest.raises(ValueProblem, match=r"'\.5' is not an integer"):
        parse_int(".5", {})
    with pytest.raises(ValueProblem, match="not an integer"):
        parse_int("x1", {})
    with pytest.raises(ValueProblem, match="not a number"):
        parse_float("", {})
    with pytest.raises(ValueProblem, match="not a number"):
        parse_float(".", {})
    with pytest.raises(ValueProblem, match="finite"):
        parse_float("1e999", {})
    with pytest.raises(ValueProblem, match="valid values: true, false, yes, no, 1, 0"):
        parse_bool("maybe")
    with pytest.raises(ValueProblem):
        parse_bool("2")
