"""The README and docs/ hold together: the README stays short, every relative link and `#anchor` resolves (GitHub's
heading slugs), every docs page is reachable from the README, and the generated blocks `experiments.readme` fills
are where it looks for them."""

import re
from pathlib import Path

import pytest

from experiments.readme import TARGETS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md"))
PAGES = [README, *DOCS]
MAX_README_LINES = 300

_FENCE = re.compile(r"^(```|~~~).*?^\1[ \t]*$", re.S | re.M)
_CODE_SPAN = re.compile(r"(`+)(?!`).+?(?<!`)\1(?!`)", re.S)
_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_HEADING = re.compile(r"^(#{1,6})[ \t]+(.+?)[ \t]*#*[ \t]*$", re.M)
_HTML_ID = re.compile(r"<a\s+(?:name|id)=\"([^\"]+)\"", re.I)


def _prose(text: str) -> str:
    """`text` without fenced code blocks and code spans (a link inside code is not a link)."""
    return _CODE_SPAN.sub("", _FENCE.sub("", text))


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: its text as rendered (code spans and emphasis unwrapped), lowercase, every
    character but letters, digits, spaces, `-` and `_` dropped, spaces to `-` (`test_slugs_follow_githubs_rules`)."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link's text
    text = text.replace("`", "").lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """Every `#anchor` a link into `path` may name: its headings' slugs (a repeated slug gets `-1`, `-2`, ... as on
    GitHub) and explicit `<a name=...>` / `id=` anchors."""
    seen: dict[str, int] = {}
    out = set()
    for _, text in _HEADING.findall(_FENCE.sub("", path.read_text())):
        s = slug(text)
        n = seen.get(s, 0)
        out.add(s if n == 0 else f"{s}-{n}")
        seen[s] = n + 1
    return out | set(_HTML_ID.findall(path.read_text()))


def links(path: Path) -> list[str]:
    """The targets of the Markdown links and images in `path`'s prose."""
    return _LINK.findall(_prose(path.read_text()))


def problems(path: Path) -> list[str]:
    """Every relative link of `path` that does not resolve: a missing file or folder, or an anchor with no heading
    of that slug in its target."""
    out = []
    for target in links(path):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
            continue
        file_part, _, anchor = target.partition("#")
        dest = (path.parent / file_part).resolve() if file_part else path
        if not dest.exists():
            out.append(f"{path.name}: {target} (no such file)")
        elif anchor:
            if dest.suffix != ".md" or anchor not in anchors(dest):
                out.append(f"{path.name}: {target} (no heading #{anchor} in {dest.name})")
    return out


@pytest.mark.parametrize("heading,expected", [
    ("Beyond the paper: `star-plus`, near-optimal", "beyond-the-paper-star-plus-near-optimal"),
    ("The tracking point: `vehicle.rear_overhang`", "the-tracking-point-vehiclerear_overhang"),
    ("Bench-MR's polygon worlds", "bench-mrs-polygon-worlds"),
    ("Figs. 10 and 11, reproduced", "figs-10-and-11-reproduced"),
])
def test_slugs_follow_githubs_rules(heading, expected):
    assert slug(heading) == expected


def test_the_readme_is_under_300_lines():
    assert len(README.read_text().splitlines()) < MAX_README_LINES


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_relative_link_and_anchor_resolves(page):
    assert problems(page) == []


def test_a_broken_link_or_anchor_is_reported(tmp_path):
    (tmp_path / "other.md").write_text("# Other page\n\n## A section: `code`, too\n")
    page = tmp_path / "page.md"
    page.write_text("# Page\n\n[fine](other.md#a-section-code-too) [self](#page) `[not a link](nowhere.md)`\n"
                    "[gone](missing.md) [bad anchor](other.md#no-such-section) [here](#nope)\n"
                    "```\n[in code](also-missing.md)\n```\n")
    assert problems(page) == ["page.md: missing.md (no such file)",
                              "page.md: other.md#no-such-section (no heading #no-such-section in other.md)",
                              "page.md: #nope (no heading #nope in page.md)"]


def test_every_docs_page_is_linked_from_the_readme():
    linked = {(README.parent / t.partition("#")[0]).resolve() for t in links(README) if t.partition("#")[0]}
    assert [p.name for p in DOCS if p.resolve() not in linked] == []


def test_the_generated_blocks_are_in_the_pages_experiments_readme_fills():
    for tag, page in TARGETS.items():
        text = (ROOT / page).read_text()
        opening, closing = f"<!-- {tag} -->\n", f"<!-- /{tag} -->"
        assert text.count(opening) == 1 and text.count(closing) == 1, (page, tag)
        assert text.index(opening) < text.index(closing), (page, tag)
    readme = README.read_text()
    assert [tag for tag in TARGETS if f"<!-- {tag} -->" in readme] == []  # they moved with their sections
