"""hmco.toml_limits: the bounds checked before tomllib (16 MiB of text, 16 dotted key parts, 16 levels
of nesting), exactly at the limits, with everything that must not count (strings, comments, values)."""
import glob
import os
import sys
import tomllib

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "analysis", "python"))
from hmco import toml_limits as tl  # noqa: E402


def key(parts, sep="."):
    return sep.join(f"k{i}" for i in range(parts))


def rejects(text, limit):
    with pytest.raises(tl.TomlLimitError) as e:
        tl.check(text)
    assert e.value.limit == limit
    assert isinstance(e.value, ValueError)
    return str(e.value)


def accepts(text):
    tl.check(text)
    return tomllib.loads(text)


def test_limits_are_those_of_the_cpp_side():
    assert (tl.MAX_KEY_PARTS, tl.MAX_NESTING, tl.MAX_TEXT_BYTES) == (16, 16, 16 * 1024 * 1024)


@pytest.mark.parametrize("template", [
    "{k} = 1\n",
    "  {k}   = 'x' # comment\n",
    "[{k}]\n",
    "[[{k}]]\n",
    "[ {k} ]\na = 1\n",
    "t = {{ {k} = 1 }}\n",
    "t = {{ a = 1, {k} = 2 }}\n",
    "arr = [ {{ {k} = 1 }} ]\n",
    "a = 1\n[t]\nb = [1, 2]\n{k} = \"v\"\n",
], ids=["kv", "kv_spaces", "table", "array_of_tables", "table_spaces", "inline", "inline_second", "inline_in_array",
        "later_line"])
def test_dotted_parts(template):
    for sep in (".", " . ", "\t.\t"):
        accepts(template.format(k=key(16, sep)))
        msg = rejects(template.format(k=key(17, sep)), "dotted key parts")
        assert "key has 17 dotted parts, at most 16 allowed" in msg


def test_quoted_parts_count_once():
    quoted = '"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s"'
    literal = "'a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s'"
    cfg = accepts(f"{quoted}.{literal}.x = 1\n[{quoted}.t]\ny = 2\n")
    assert cfg["a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s"]["a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s"]["x"] == 1
    accepts(".".join(['"p.q"'] * 16) + " = 1")
    rejects(".".join(['"p.q"'] * 17) + " = 1", "dotted key parts")
    rejects(".".join(["'p'"] * 17) + " = 1", "dotted key parts")
    accepts('"esc\\".aped" = 1\n')


def test_dots_and_brackets_elsewhere_do_not_count():
    dots = "x." * 100
    brackets = "[[[[[[[[[[[[[[[[[[{{{{{{{{{{{{{{{{{{"
    accepts(f'''# {dots} {brackets}
a = "{dots}{brackets}"
b = '{dots}{brackets}'
c = """
{dots}
{brackets} \\""" still inside "" ""\\\\
"""
d = \'\'\'
{dots}{brackets} '' '
\'\'\'
e = 3.14159
f = 1979-05-27 07:32:00
g = [1.5, 2.5, # {brackets} {dots}
     3.5]
h = """ends with quotes"""""
i = \'\'\'ends with quotes\'\'\'\'\'
j = {{ s = "{dots}{brackets}", t = 1.0e10 }}
{key(16)} = "{dots}"
''')


@pytest.mark.parametrize("open_, close", [("[", "]"), ("{ a = ", " }"), ("[{ a = ", " }]")],
                         ids=["arrays", "inline_tables", "mixed"])
def test_nesting(open_, close):
    def value(levels):
        per = open_.count("[") + open_.count("{")
        return open_ * (levels // per) + "1" + close * (levels // per)
    levels_ok = 16
    accepts(f"x = {value(levels_ok)}\n")
    msg = rejects(f"x = {value(18 if open_.startswith('[{') else 17)}\n", "nesting depth")
    assert msg == "line 1: arrays / inline tables nested 17 deep, at most 16 allowed"


def test_nesting_across_lines_and_after_trailing_commas():
    accepts("x = [\n" + "[\n" * 15 + "1,\n" + "],\n" * 15 + "]\n")
    rejects("x = [\n" + "[ # c\n" * 16 + "1,\n" + "],\n" * 16 + "]\n", "nesting depth")
    accepts("".join(f"a{i} = [[1], [2], [[3]], []]\n" for i in range(50)))  # siblings do not add up


def test_huge_inputs_answer_at_once():
    """Linear scanning: tomllib alone takes minutes on the first and recurses on the second."""
    msg = rejects(key(50_000) + " = 1\n", "dotted key parts")
    assert msg == "line 1: key has 50000 dotted parts, at most 16 allowed"
    rejects("[" + key(50_000) + "]\n", "dotted key parts")
    rejects("x = " + "[" * 50_000 + "]" * 50_000 + "\n", "nesting depth")
    rejects("x = " + "{a=" * 50_000 + "1" + "}" * 50_000 + "\n", "nesting depth")
    rejects("a = 1\n" * 1000 + "b = [" + "[" * 100_000, "nesting depth")


def test_text_size():
    tl.check("#" * tl.MAX_TEXT_BYTES)
    assert rejects("#" * (tl.MAX_TEXT_BYTES + 1), "text size") == \
        "text is 16777217 bytes, at most 16777216 (16 MiB) allowed"
    # Bytes, not characters: 2-byte characters.
    rejects("#" + "é" * (tl.MAX_TEXT_BYTES // 2), "text size")


def test_line_numbers():
    msg = rejects("a = 1\n\n# c\n[t]\n" + key(20) + " = 2\n", "dotted key parts")
    assert msg.startswith("line 5: key has 20 dotted parts")


def test_invalid_toml_still_bounded():
    # The scanner resynchronises after an unterminated string or junk in an array ...
    rejects('a = "unterminated\n' + key(17) + " = 1\n", "dotted key parts")
    rejects("a = [1 2 3]\n" + key(17) + " = 1\n", "dotted key parts")
    # ... and invalid but bounded text goes on to tomllib, which rejects it.
    tl.check("a = \n[b\n= 1\n{{{\n")
    with pytest.raises(tomllib.TOMLDecodeError):
        tl.loads("a = \n[b\n")


def test_real_configs():
    paths = glob.glob(os.path.join(REPO, "data", "**", "*.toml"), recursive=True)
    paths += glob.glob(os.path.join(REPO, "studies", "**", "*.toml"), recursive=True)
    assert paths
    for p in paths:
        text = open(p, encoding="utf-8").read()
        assert tl.loads(text) == tomllib.loads(text), p


def test_only_text():
    with pytest.raises(TypeError):
        tl.check(b"a = 1")
