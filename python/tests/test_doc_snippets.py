"""Every ```python block of README.md and docs/*.md runs as written (the
convention is in docs/contributing.md; the ```cpp blocks are compiled by the
ctest test docs.cpp_snippets, tests/doc_snippets.cmake).

A block runs as a script of its own, in a fresh namespace and a temporary
working directory, with Matplotlib's Agg backend. A block right after the
line <!-- snippet: continued --> runs in the namespace of the block before
it in the same file. A marker comment may span lines: "<!-- snippet:
continued" (or "fragment", which for Python means nothing more), then lines
of code the block assumes, then "-->" right before the fence; they run
before the block. Tracebacks name the Markdown file and line."""

import os
import re
import sys

import pytest

SOURCE = os.environ.get("SOARING_SOURCE_DIR")
MARKER = re.compile(r"^\s*<!-- snippet: ([a-z]+)\s*(-->)?\s*$")


def markdown_files():
    if not SOURCE or not os.path.isdir(SOURCE):
        return []
    docs = os.path.join(SOURCE, "docs")
    return ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir(docs) if f.endswith(".md"))


def python_blocks(rel):
    """The ```python blocks of one Markdown file, in order: dicts with the
    first code line, the marker ("" without one) and the code, given lines
    first, padded so that line numbers are the file's."""
    lines = open(os.path.join(SOURCE, rel), encoding="utf-8").read().split("\n")
    blocks, marker, given, i = [], "", [], 0
    while i < len(lines):
        line = lines[i]
        m = MARKER.match(line)
        if m:
            marker, given = m.group(1), []
            assert marker in ("fragment", "continued"), f"{rel}:{i + 1}: unknown marker {marker!r}"
            if not m.group(2):  # a multi-line comment: the given lines, then -->
                i += 1
                while lines[i].strip() != "-->":
                    given.append((i + 1, lines[i]))
                    i += 1
            i += 1
            assert lines[i].lstrip().startswith("```"), f"{rel}:{i + 1}: the marker is not before a fence"
            continue
        if line.lstrip().startswith("```"):
            language = line.strip()[3:].strip()
            start = i + 2  # the block's first line, 1-based
            i += 1
            while not lines[i].lstrip().startswith("```"):
                i += 1
            if language == "python":
                code = [""] * (start - 1)
                for number, text in given:
                    code[number - 1] = text
                code += lines[start - 1:i]
                blocks.append({"line": start, "marker": marker, "code": "\n".join(code)})
            marker, given = "", []
        i += 1
    return blocks


def chains():
    """The blocks grouped into runs: a block and the continued blocks after it."""
    out = []
    for rel in markdown_files():
        for block in python_blocks(rel):
            if block["marker"] == "continued":
                assert out and out[-1][0] == rel, f"{rel}:{block['line']}: continued with no block before it"
                out[-1][1].append(block)
            else:
                out.append((rel, [block]))
    return out


CHAINS = chains()


def test_the_docs_have_python_blocks():
    if not SOURCE:
        pytest.skip("SOARING_SOURCE_DIR is not set (run the tests through ctest)")
    assert sum(len(blocks) for _, blocks in CHAINS) >= 4


def test_the_field_slice_takes_five_lines():
    if not SOURCE:
        pytest.skip("SOARING_SOURCE_DIR is not set (run the tests through ctest)")
    text = open(os.path.join(SOURCE, "docs", "python.md"), encoding="utf-8").read()
    block = text.split("## A field slice in five lines", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    assert len(block.strip().splitlines()) == 5


@pytest.mark.parametrize("rel, blocks", CHAINS, ids=[f"{rel}:{blocks[0]['line']}" for rel, blocks in CHAINS])
def test_block_runs(rel, blocks, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__main__"}
    try:
        for block in blocks:
            exec(compile(block["code"], os.path.join(SOURCE, rel), "exec"), namespace)
    except ModuleNotFoundError as e:
        if e.name != "matplotlib":  # a plotting block without Debian's python3-matplotlib
            raise
        pytest.skip("matplotlib is not installed")
    finally:
        if "matplotlib.pyplot" in sys.modules:
            sys.modules["matplotlib.pyplot"].close("all")
