"""Read Nau3D's XML family (.xml, .mlib) into light nodes that remember where they came from.

Two paths produce the same `Node` tree:
- well-formed files go through lxml with a locked-down parser (no DTD, no entity expansion, no
  network); positions are recovered by walking the source text in document order;
- TinyXML-era files (unquoted values, `--` in comments, text before `<?xml`) go through our own
  tolerant tokenizer, which follows the rules of nau3d-format.md §2.1.
Values stay raw strings: numbers are read by prefix later, as TinyXML's sscanf did.
"""
from __future__ import annotations

import os
import re

from ..errors import LoadError, Location, SourceText

_NAME_START = re.compile(r"[A-Za-z_:]")
_NAME = re.compile(r"[A-Za-z_:][A-Za-z0-9_:.\-]*")
_WS = " \t\r\n"
_PREDEFINED = {"lt": "<", "gt": ">", "amp": "&", "quot": '"', "apos": "'"}
_ENTITY = re.compile(r"&(#x[0-9A-Fa-f]+|#[0-9]+|[A-Za-z_][A-Za-z0-9_.\-]*);")
_DTD = re.compile(r"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)

MAX_FILE_BYTES = 64 * 1024 * 1024  # a project file larger than this is not a hand-written project


class Node:
    """An element: tag, raw attribute strings, children, and offsets into its source."""

    __slots__ = ("tag", "attrs", "attr_offsets", "children", "source", "offset")

    def __init__(self, tag: str, source: SourceText, offset: int):
        self.tag = tag
        self.attrs: dict[str, str] = {}
        self.attr_offsets: dict[str, int] = {}
        self.children: list[Node] = []
        self.source = source
        self.offset = offset

    @property
    def loc(self) -> Location:
        return Location(self.source, self.offset)

    def attr_loc(self, name: str) -> Location:
        return Location(self.source, self.attr_offsets.get(name, self.offset))

    def get(self, name: str, default: str | None = None) -> str | None:
        return self.attrs.get(name, default)

    def find(self, tag: str) -> "Node | None":
        for child in self.children:
            if child.tag == tag:
                return child
        return None

    def findall(self, tag: str) -> list["Node"]:
        return [c for c in self.children if c.tag == tag]

    def __repr__(self) -> str:
        return f"<Node {self.tag} {self.attrs} at {self.loc}>"

    def same_as(self, other: "Node") -> bool:
        """Structural and positional equality (used to check both reading paths agree)."""
        return (
            self.tag == other.tag
            and self.attrs == other.attrs
            and self.offset == other.offset
            and self.attr_offsets == other.attr_offsets
            and len(self.children) == len(other.children)
            and all(a.same_as(b) for a, b in zip(self.children, other.children))
        )


def read_file(path: str, *, strict: bool = False, raw: bytes | None = None) -> Node:
    """Read `path` (or its bytes `raw`, already read) and return its root node. Raises LoadError with
    file:line:col on bad input; a FIFO, device or folder is refused without blocking."""
    from ..files import read_regular

    if raw is None:
        raw = read_regular(path, "project file", limit=MAX_FILE_BYTES)
    return read_bytes(raw, path, strict=strict)


_DECLARED_ENCODING = re.compile(rb"""^\s*<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._\-]+)["']""")


def _decode(raw: bytes) -> str:
    """UTF-8 unless the XML declaration names another encoding Python knows."""
    m = _DECLARED_ENCODING.match(raw[:200])
    if m:
        try:
            return raw.decode(m.group(1).decode("ascii"), errors="replace")
        except (LookupError, UnicodeError, ValueError):  # unknown, or not a text encoding (idna...)
            pass
    return raw.decode("utf-8", errors="replace")


def read_bytes(raw: bytes, path: str, *, strict: bool = False, force_tolerant: bool = False) -> Node:
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    text = _decode(raw)
    source = SourceText(path, text)
    if "\x00" in text:
        raise LoadError("file contains NUL bytes: not an XML text file", Location(source, text.index("\x00")))
    if strict:
        # our tokenizer first: it refuses DTDs (outside comments) before any parser could expand them
        tree = _Tokenizer(source).parse()
        _strict_check(raw, source)
        return tree
    if not force_tolerant and not _DTD.search(text):
        root = _read_with_lxml(raw, source)
        if root is not None:
            return root
    return _Tokenizer(source).parse()


# ----------------------------------------------------------------------------------------- lxml

def _lxml_parser():
    from lxml import etree

    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
                           huge_tree=False, recover=False, remove_blank_text=False)


def _read_with_lxml(raw: bytes, source: SourceText) -> Node | None:
    from lxml import etree

    try:
        tree = etree.fromstring(raw.lstrip(), _lxml_parser()).getroottree()
    except (etree.XMLSyntaxError, ValueError):
        return None
    text = source.text
    cursor = 0
    scanner = _Tokenizer(source)
    root_el = tree.getroot()
    # comments and processing instructions before the root can contain '<tag', so walk them too
    for sibling in reversed(list(root_el.itersiblings(preceding=True))):
        cursor = _skip_special(text, cursor, sibling)
        if cursor < 0:
            return None

    def build(el) -> Node | None:
        nonlocal cursor
        tag = el.tag
        pos = _find_tag(text, tag, cursor)
        if pos < 0:
            return None
        # lxml vouches for the structure; attributes are re-read raw at this position, as TinyXML
        # keeps them (no whitespace normalisation, prefixes as written)
        node, _end, _closed = scanner._element(pos)
        if len(node.attrs) != len(el.attrib):
            return None
        cursor = pos + 1 + len(tag)
        for child in el:
            if isinstance(child.tag, str):
                sub = build(child)
                if sub is None:
                    return None
                node.children.append(sub)
            else:
                cursor = _skip_special(text, cursor, child)
                if cursor < 0:
                    return None
        return node

    return build(root_el)


def _skip_special(text: str, cursor: int, el) -> int:
    from lxml import etree

    if isinstance(el, etree._Comment):
        start = text.find("<!--", cursor)
        end = text.find("-->", start + 4) if start >= 0 else -1
        return end + 3 if end >= 0 else -1
    start = text.find("<?", cursor)
    end = text.find("?>", start + 2) if start >= 0 else -1
    return end + 2 if end >= 0 else -1


def _find_tag(text: str, tag: str, cursor: int) -> int:
    pattern = re.compile("<" + re.escape(tag) + r"(?=[\s/>])")
    while True:
        m = pattern.search(text, cursor)
        if not m:
            return -1
        # CDATA may hide a '<tag' in text content; skip past any CDATA section we land in
        cdata = text.rfind("<![CDATA[", cursor, m.start())
        if cdata >= 0 and text.find("]]>", cdata) > m.start():
            cursor = text.find("]]>", cdata) + 3
            continue
        return m.start()


def _strict_check(raw: bytes, source: SourceText) -> None:
    """--strict: the file must be well-formed XML (our tokenizer has already refused DTDs)."""
    from lxml import etree

    stripped = raw.lstrip()
    skipped_lines = raw[: len(raw) - len(stripped)].count(b"\n")  # keep lxml's line numbers true
    try:
        etree.fromstring(stripped, _lxml_parser())
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (1, 1)
        raise LoadError(f"not well-formed XML (--strict): {exc.msg}",
                        Location.at(source.path, line + skipped_lines, col)) from None


# ------------------------------------------------------------------------------ tolerant tokenizer

class _Tokenizer:
    """TinyXML 2.6-compatible reading, as described in nau3d-format.md §2.1."""

    def __init__(self, source: SourceText):
        self.src = source
        self.text = source.text
        self.n = len(self.text)

    def fail(self, message: str, offset: int):
        raise LoadError(message, Location(self.src, offset))

    def parse(self) -> Node:
        text, n = self.text, self.n
        i = 0
        root: Node | None = None
        stack: list[Node] = []
        while i < n:
            lt = text.find("<", i)
            if lt < 0:
                break
            i = lt
            if text.startswith("<!", i) or text.startswith("<?", i):
                i = self._skip_markup(i)
            elif text.startswith("</", i):
                i, done = self._close(i, stack, root)
                if done:
                    break
            else:
                if i + 1 >= n or not _NAME_START.match(text, i + 1):
                    self.fail("'<' must start an element, a comment or a declaration "
                              "(write '&lt;' for a literal '<')", i)
                if root is not None and not stack:
                    break  # anything after the root element is ignored
                node, i, closed = self._element(i)
                if stack:
                    stack[-1].children.append(node)
                else:
                    root = node
                if not closed:
                    stack.append(node)
                elif root is node:
                    break
        if root is None:
            self.fail("no root element: the file holds no XML element", 0)
        if stack:
            open_el = stack[-1]
            self.fail(f"element <{open_el.tag}> opened here is never closed (file truncated?)", open_el.offset)
        return root

    def _skip_markup(self, i: int) -> int:
        """Past a comment, CDATA section, declaration or processing instruction at `i` (a DTD or an
        entity declaration is refused)."""
        text = self.text
        if text.startswith("<!--", i):
            end = text.find("-->", i + 4)
            if end < 0:
                self.fail("comment opened here is never closed (missing '-->')", i)
            return end + 3
        elif text.startswith("<![CDATA[", i):
            end = text.find("]]>", i + 9)
            if end < 0:
                self.fail("CDATA section opened here is never closed (missing ']]>')", i)
            return end + 3
        elif text.startswith("<!", i):
            if _DTD.match(text, i):
                self.fail("DTD and entity declarations are refused: nauscat never expands entities "
                          "and never fetches external references", i)
            end = text.find(">", i)
            if end < 0:
                self.fail("declaration opened here is never closed (missing '>')", i)
            return end + 1
        end = text.find("?>", i + 2)  # a processing instruction
        if end < 0:
            end = text.find(">", i + 2)
            if end < 0:
                self.fail("processing instruction opened here is never closed (missing '?>')", i)
            return end + 1
        return end + 2

    def _close(self, i: int, stack: list[Node], root: Node | None) -> tuple[int, bool]:
        """A closing tag at `i`: the open elements down to its own are closed. Returns (where parsing
        goes on, whether the root element has ended)."""
        text, n = self.text, self.n
        m = _NAME.match(text, i + 2)
        if not m:
            self.fail("expected an element name after '</'", i + 2)
        name = m.group(0)
        j = self._skip_ws(m.end())
        if j >= n or text[j] != ">":
            self.fail(f"expected '>' to end the closing tag </{name}>", j)
        for depth in range(len(stack) - 1, -1, -1):
            if stack[depth].tag == name:
                del stack[depth:]
                break
        else:
            if root is not None and not stack:
                return i, True  # text after the root element is ignored, as TinyXML does
            self.fail(f"closing tag </{name}> does not match any open element"
                      + (f" (innermost open: <{stack[-1].tag}>)" if stack else ""), i)
        return j + 1, root is not None and not stack

    def _skip_ws(self, i: int) -> int:
        text, n = self.text, self.n
        while i < n and text[i] in _WS:
            i += 1
        return i

    def _element(self, lt: int) -> tuple[Node, int, bool]:
        text, n = self.text, self.n
        m = _NAME.match(text, lt + 1)
        if not m:
            self.fail("an element name starts with an ASCII letter, '_' or ':'", lt + 1)
        node = Node(m.group(0), self.src, lt + 1)
        i = m.end()
        while True:
            while i < n and (text[i] in _WS or text[i] == ","):
                i += 1
            if i >= n:
                self.fail(f"start tag <{node.tag}> is never closed (missing '>')", lt)
            ch = text[i]
            if ch == ">":
                return node, i + 1, False
            if ch == "/":
                if i + 1 < n and text[i + 1] == ">":
                    return node, i + 2, True
                self.fail(f"unexpected '/' inside <{node.tag}> (unquoted values cannot contain '/'; quote them)", i)
            am = _NAME.match(text, i)
            if not am:
                self.fail(f"unexpected character {ch!r} inside <{node.tag}>: expected an attribute name, '>' or '/>'", i)
            name, name_at = am.group(0), i
            i = self._skip_ws(am.end())
            value = ""
            if i < n and text[i] == "=":
                i = self._skip_ws(i + 1)
                if i >= n:
                    self.fail(f"attribute '{name}' has no value", name_at)
                if text[i] in "\"'":
                    quote = text[i]
                    end = text.find(quote, i + 1)
                    if end < 0:
                        self.fail(f"value of attribute '{name}' opened here is never closed (missing {quote})", i)
                    value = text[i + 1:end]
                    i = end + 1
                else:
                    j = i
                    while j < n and text[j] not in _WS and text[j] not in "/>":
                        j += 1
                    value = text[i:j]
                    i = j
            if name in node.attrs:
                self.fail(f"attribute '{name}' appears twice in <{node.tag}>", name_at)
            node.attrs[name] = self._decode(value, name_at)
            node.attr_offsets[name] = name_at

    def _decode(self, value: str, at: int) -> str:
        if "&" not in value:
            return value

        def repl(m: re.Match) -> str:
            ref = m.group(1)
            if ref.startswith("#x"):
                return _char(_int_or_big(ref[2:], 16))
            if ref.startswith("#"):
                return _char(_int_or_big(ref[1:], 10))
            if ref in _PREDEFINED:
                return _PREDEFINED[ref]
            self.fail(f"undefined entity '&{ref};': only &lt; &gt; &amp; &quot; &apos; and character "
                      "references are read (nauscat never expands entities)", at)
            return ""

        return _ENTITY.sub(repl, value)


def _char(code: int) -> str:
    try:
        return chr(code)
    except (ValueError, OverflowError):
        return "\ufffd"


def _int_or_big(text: str, base: int) -> int:
    """A character reference's number; one too long to convert is simply not a character."""
    if len(text) > 12:
        return -1
    return int(text, base)
