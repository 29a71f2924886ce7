"""A docs page that shows a file whole marks it `<!-- listing: PATH -->` (PATH relative to docs/)
before its code block: the block must be the file, byte for byte, so that the page never drifts
from the code that the tests build and run. (docs/tutorial.md's listings, named relative to its
example's folder, are checked by tests/install/test_install_and_example.sh.)"""
import pathlib
import re

DOCS = pathlib.Path(__file__).resolve().parents[2] / "docs"
LISTING = re.compile(r"<!-- listing: (\S+) -->\n```[a-z]*\n(.*?)```", re.S)


def listings():
    for page in sorted(DOCS.glob("*.md")):
        if page.name == "tutorial.md":
            continue
        for path, body in LISTING.findall(page.read_text(encoding="utf-8")):
            yield page.name, path, body


def test_multi_phase_shows_its_example():
    assert ("multi-phase.md", "examples/burn_coast_burn/burn_coast_burn.cpp") in {
        (page, path) for page, path, _ in listings()}


def test_every_listing_is_its_file():
    for page, path, body in listings():
        assert (DOCS / path).read_text(encoding="utf-8") == body, f"{page}: the listing of {path} differs from the file"
