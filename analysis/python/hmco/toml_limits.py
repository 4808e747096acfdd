"""Size limits of TOML text, checked before tomllib parses it.

tomllib is quadratic in the number of parts of a dotted key (a 50 000-part key takes minutes) and
recursive in the nesting of arrays and inline tables, so text from a file is first scanned here, in
one linear, non-recursive pass, against the limits the C++ side applies to every TOML text
(engine/toml_limits.hpp: kMaxTomlBytes, kMaxKeyParts, kMaxNesting; same messages):

* MAX_TEXT_BYTES = 16 MiB of text (UTF-8 bytes);
* MAX_KEY_PARTS = 16 dotted parts in one key, as written: a bare key, a table header `[a.b]`,
  an array-of-tables header `[[a.b]]`, or a key inside an inline table (`{ a.b = 1 }`); a quoted
  part ("a.b" or 'a.b') counts as one part, and dots inside strings or values never count;
* MAX_NESTING = 16 levels of arrays / inline tables inside one another (`[[1]]` is 2 levels;
  table headers are not nesting).

The scanner knows TOML's lexical structure: basic, literal and multi-line strings (escapes, the up
to two extra quotes before a multi-line closing delimiter), comments, and where keys and values
stand. It does not validate TOML; on invalid text it keeps scanning conservatively (tomllib then
rejects the text, without reaching any unbounded construct the scanner passed over).

check(text) raises TomlLimitError (a ValueError; `.limit` is "text size", "dotted key parts" or
"nesting depth"; `.line` the 1-based line, 0 for the size) with the C++ message, e.g. "line 3: key
has 50000 dotted parts, at most 16 allowed"; loads(text) checks, then returns tomllib.loads(text).
"""
from __future__ import annotations

import re
import tomllib

from . import limits

# The C++ side's numbers (engine/limits.hpp, via the generated hmco.limits).
MAX_TEXT_BYTES = limits.MAX_TEXT_BYTES
MAX_KEY_PARTS = limits.MAX_KEY_PARTS
MAX_NESTING = limits.MAX_NESTING


class TomlLimitError(ValueError):
    """TOML text beyond one of the limits above."""

    def __init__(self, limit: str, line: int, message: str):
        super().__init__(f"line {line}: {message}" if line else message)
        self.limit, self.line = limit, line


# Lexical pieces (each regex is unambiguous, so matching is linear in the matched length).
_WS = re.compile(r"[ \t]*")
_WS_NL_COMMENT = re.compile(r"(?:[ \t\r\n]+|#[^\n]*)*")  # inside arrays: newlines and comments too
_COMMENT = re.compile(r"#[^\n]*")
_BASIC = re.compile(r'"[^"\\\r\n]*(?:\\.[^"\\\r\n]*)*"?')
_LITERAL = re.compile(r"'[^'\r\n]*'?")
_ML_BASIC = re.compile(r'"""[^"\\]*(?:(?:\\.|"(?!""))[^"\\]*)*(?:"{3,5})?', re.S)
_ML_LITERAL = re.compile(r"'''[^']*(?:'(?!'')[^']*)*(?:'{3,5})?")
_BARE_KEY = re.compile(r"[^ \t\r\n.=\[\]{},#\"']+")
_BARE_VALUE = re.compile(r"[^ \t\r\n=\[\]{},#\"']+")  # numbers, booleans, dates (dots included)

# Fast path for the common line: blank, a comment, or `key = scalar / one-line string` with a bare
# key of at most MAX_KEY_PARTS parts. Nothing in such a line can reach a limit; any other line (a
# longer key included, which this does not match) goes through the scanner below.
_SIMPLE_LINE = re.compile(
    r"[ \t]*(?:[A-Za-z0-9_-]+(?:[ \t]*\.[ \t]*[A-Za-z0-9_-]+){0,%d}[ \t]*=[ \t]*"
    r"""(?:[^ \t\r\n=\[\]{},#"']+|"[^"\\\r\n]*"|'[^'\r\n]*')[ \t]*)?(?:#[^\n]*)?(?:\r?\n|\Z)"""
    % (MAX_KEY_PARTS - 1))

_LINE, _VALUE, _AFTER, _INLINE_KEY = range(4)


def _line_of(text: str, i: int) -> int:
    return text.count("\n", 0, i) + 1


def _string(text: str, i: int) -> int:
    """End of the string starting at text[i] (a quote); an unterminated one ends at its line end
    (single-line) or at the end of the text (multi-line)."""
    if text.startswith('"""', i):
        return _ML_BASIC.match(text, i).end()
    if text.startswith("'''", i):
        return _ML_LITERAL.match(text, i).end()
    return (_BASIC if text[i] == '"' else _LITERAL).match(text, i).end()


def _key(text: str, i: int) -> int:
    """Scans a (dotted) key from i; returns the position after it. Raises for more than
    MAX_KEY_PARTS parts, after counting them all (each part is read once: linear)."""
    n = len(text)
    parts = 0
    start = i
    while True:
        i = _WS.match(text, i).end()
        if i >= n:
            break
        c = text[i]
        if c == '"' or c == "'":
            # tomllib reads a key part as a one-line string; a multi-line opener is a syntax error
            # there, but scanning it as a multi-line string would hide what follows, so don't.
            i = (_BASIC if c == '"' else _LITERAL).match(text, i).end()
        else:
            m = _BARE_KEY.match(text, i)
            if m is None:
                break
            i = m.end()
        parts += 1
        i = _WS.match(text, i).end()
        if i < n and text[i] == ".":
            i += 1
            continue
        break
    if parts > MAX_KEY_PARTS:
        raise TomlLimitError("dotted key parts", _line_of(text, start),
                             f"key has {parts} dotted parts, at most {MAX_KEY_PARTS} allowed")
    return i


def _key_and_equals(text: str, i: int) -> tuple[int, int]:
    """A key at i, then `=`: (after the `=`, _VALUE); a key without `=`: (after it, _AFTER)."""
    i = _WS.match(text, _key(text, i)).end()
    if i < len(text) and text[i] == "=":
        return i + 1, _VALUE
    return i, _AFTER


def check(text: str) -> None:
    """Raises TomlLimitError if `text` exceeds MAX_TEXT_BYTES, MAX_KEY_PARTS or MAX_NESTING."""
    if not isinstance(text, str):
        raise TypeError(f"TOML text must be str, not {type(text).__name__}")
    if len(text) > 4 * MAX_TEXT_BYTES:  # more bytes than characters; don't copy a huge text to count them
        size = f"more than {4 * MAX_TEXT_BYTES}"
    else:
        size = len(text.encode("utf-8", "surrogatepass"))
    if isinstance(size, str) or size > MAX_TEXT_BYTES:
        raise TomlLimitError("text size", 0, f"text is {size} bytes, at most {MAX_TEXT_BYTES} (16 MiB) allowed")
    n = len(text)
    stack: list[str] = []  # open arrays '[' and inline tables '{'
    state = _LINE
    i = 0
    last = (-1, -1)
    while i < n:
        if (i, state) == last:  # safety net: every step consumes text or changes state
            i += 1
            continue
        last = (i, state)
        if state == _LINE:  # start of a top-level expression
            m = _SIMPLE_LINE.match(text, i)
            if m is not None and m.end() > i:
                i = m.end()
                continue
            i = _WS.match(text, i).end()
            if i >= n:
                break
            c = text[i]
            if c == "\n" or c == "\r":
                i += 1
            elif c == "#":
                i = _COMMENT.match(text, i).end()
            elif c == "[":  # [table] or [[array of tables]]
                i += 2 if text.startswith("[[", i) else 1
                i = _WS.match(text, _key(text, i)).end()
                for _ in range(2):
                    if i < n and text[i] == "]":
                        i += 1
                state = _AFTER
            else:
                i, state = _key_and_equals(text, i)
        elif state == _VALUE:  # a value is expected
            in_array = bool(stack) and stack[-1] == "["
            i = (_WS_NL_COMMENT if in_array else _WS).match(text, i).end()
            if i >= n:
                break
            c = text[i]
            if c == "[" or c == "{":
                stack.append(c)
                if len(stack) > MAX_NESTING:
                    raise TomlLimitError("nesting depth", _line_of(text, i),
                                         f"arrays / inline tables nested {MAX_NESTING + 1} deep, at most "
                                         f"{MAX_NESTING} allowed")
                i += 1
                state = _VALUE if c == "[" else _INLINE_KEY
            elif c == "]" and in_array:  # empty array, or after a trailing comma
                stack.pop()
                i += 1
                state = _AFTER
            elif c == '"' or c == "'":
                i = _string(text, i)
                state = _AFTER
            elif c == "\n" or c == "\r" or c == "#":  # value missing (invalid): go on after it
                state = _AFTER
            else:
                m = _BARE_VALUE.match(text, i)
                i = m.end() if m else i + 1
                state = _AFTER
        elif state == _AFTER:  # after a value / header: a separator, a closer or the line end
            top = stack[-1] if stack else ""
            i = (_WS_NL_COMMENT if top == "[" else _WS).match(text, i).end()
            if i >= n:
                break
            c = text[i]
            if not top and (c == "\n" or c == "\r"):
                i += 1
                state = _LINE
            elif not top and c == "#":
                i = _COMMENT.match(text, i).end()
            elif top and c == ",":
                i += 1
                state = _VALUE if top == "[" else _INLINE_KEY
            elif (top == "[" and c == "]") or (top == "{" and c == "}"):
                stack.pop()
                i += 1
            elif c == '"' or c == "'":  # invalid here; skip it as a whole
                i = _string(text, i)
            elif c == "[" or c == "{":  # invalid here; count it as nesting all the same
                state = _VALUE
            else:  # the rest of a date-time ("1979-05-27 07:32:00") or invalid text
                m = _BARE_VALUE.match(text, i)
                i = m.end() if m else i + 1
        else:  # _INLINE_KEY: a key inside an inline table, or its end
            i = _WS.match(text, i).end()
            if i >= n:
                break
            if text[i] == "}":
                stack.pop()
                i += 1
                state = _AFTER
                continue
            i, state = _key_and_equals(text, i)


def loads(text: str) -> dict:
    """tomllib.loads(text) after check(text)."""
    check(text)
    return tomllib.loads(text)
