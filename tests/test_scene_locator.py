"""The scene-text index answers every line lookup exactly as scanning the lines does.

``_Locator`` reads its answers from indexes built once per file (so a scene loads in linear time);
the scan below is the definition those answers must keep: every file:line in an error message
comes from one of these lookups.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from shaderlab.scene._text import _Locator

SCENES = Path(__file__).resolve().parent.parent / "src" / "shaderlab" / "scenes"


class _Scan:
    """Line lookups by scanning every line with a pattern: slow (quadratic per file), but plainly right."""

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines

    def table(self, header: str, nth: int = 0) -> int | None:
        pattern = re.compile(r"^\s*\[+\s*" + re.escape(header) + r"\s*\]+\s*(#.*)?$")
        hits = [i + 1 for i, line in enumerate(self.lines) if pattern.match(line)]
        return hits[nth] if nth < len(hits) else None

    def section(self, name: str) -> int | None:
        header = re.compile(r"^\s*\[+\s*" + re.escape(name) + r"\s*[.\]]")
        assign = re.compile(r"^\s*" + re.escape(name) + r"\s*[.=]")
        for i, line in enumerate(self.lines):
            if header.match(line) or assign.match(line):
                return i + 1
        return None

    def name(self, name: str, start: int | None = None, nth: int = 0) -> int | None:
        pattern = re.compile(r"(^|[{,\s])name\s*=\s*[\"']" + re.escape(name) + r"[\"']")
        hits = [i + 1 for i in range((start or 1) - 1, len(self.lines)) if pattern.search(self.lines[i])]
        return hits[nth] if nth < len(hits) else None

    def key(self, key: str, start: int | None = None) -> int | None:
        pattern = re.compile(r"(^|[{,\s])" + re.escape(key) + r"\s*=")
        begin = (start or 1) - 1
        for i in range(begin, len(self.lines)):
            if pattern.search(self.lines[i].split("#", 1)[0]):
                return i + 1
            if i > begin and start is not None and self.lines[i].lstrip().startswith("["):
                break
        return start


TRICKY = '''\
name = "tricky"   # name = "not this"
[camera]
position=[0, 0, 5]
  fov_y =45.0 # near = 1
[[nodes]] # the first node
name = 'a'
shape = { type = "sphere", radius = 1.0 }
material.diffuse = [1, 0, 0]
"quoted" = 1
[[ nodes ]]
name="b" ; x = { name = "c", program = "phong" }
children = [ { name = "d", shape = { type = "quad" } },
  {name='e',translate=[1,2,3]} ]
[nodes.textures]
diffuse_texture = "leather"
[programs."my phong"]
vertex = "a.vert"
[programs.plain]]
[textures.sky] # a cube
cube = "sky"
[[nodes]]]
name = "it's"
my phong = 3
a=b=c
{x=1,y =2}
\t\tname\t=\t"tab"
[nodes] ]
'''


def _texts() -> list[tuple[str, str]]:
    texts = [(p.name, p.read_text()) for p in sorted(SCENES.glob("*.toml"))]
    texts.append(("tricky", TRICKY))
    texts.append(("empty", ""))
    return texts


@pytest.mark.parametrize(("label", "text"), _texts(), ids=[t[0] for t in _texts()])
def test_every_lookup_agrees_with_a_scan_of_the_lines(label, text):
    lines = text.splitlines()
    fast, slow = _Locator(lines), _Scan(lines)
    words = set(re.findall(r"[A-Za-z_][A-Za-z0-9_.\-\"' ]*", text)) | set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", text))
    words |= {"nodes", "programs.plain", 'programs."my phong"', "textures.sky", "nodes.textures", "", "my phong",
              "it's", "a=b", "x", "y", "nodes] ", "nodes ]", "[nodes", " nodes", "nodes]"}
    starts = [None, 0, *range(1, len(lines) + 2)]
    for word in sorted(words):
        assert fast.section(word) == slow.section(word), (label, "section", word)
        for nth in range(3):
            assert fast.table(word, nth) == slow.table(word, nth), (label, "table", word, nth)
        for start in starts:
            assert fast.key(word, start) == slow.key(word, start), (label, "key", word, start)
            for nth in range(2):
                assert fast.name(word, start, nth) == slow.name(word, start, nth), (label, "name", word, start, nth)


def test_the_index_finds_what_the_tricky_text_means():
    loc = _Locator(TRICKY.splitlines())
    assert loc.table("nodes", 0) == 5 and loc.table("nodes", 1) == 10  # [[ nodes ]] with spaces counts
    assert loc.table('programs."my phong"') == 16
    assert loc.key("fov_y", 2) == 4 and loc.key("near", 2) == 2  # a key in a comment is not a key
    assert loc.key("translate", 10) == 13  # inside an inline table on a continued line
    assert loc.name("d", 10) == 12 and loc.name("e") == 13 and loc.name("it's") == 22
    assert loc.name("a", nth=1) is None and loc.name("tab") == 26
