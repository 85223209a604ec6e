"""The README as a newcomer reads it: short, its links lead to files, and it holds no dated entries and no word
of the project's issue tracker (its blocks run in test_code_blocks.py)."""

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text()


def test_the_readme_is_short_and_starts_with_the_two_setup_commands():
    assert len(README.splitlines()) <= 250
    first_block = README.split("```bash\n", 1)[1].split("```", 1)[0].splitlines()
    assert [line.split()[:2] for line in first_block] == [["make", "demo"], ["make", "test"]]


def test_every_link_of_the_readme_leads_to_a_file():
    targets = re.findall(r"\]\(((?!https?://)[^)#]+)\)", README)
    assert targets
    missing = [t for t in targets if not (REPO / t).exists()]
    assert not missing


def test_no_dated_entries_and_no_issue_words():
    assert not re.search(r"20\d\d-\d\d-\d\d", README)
    assert not re.search(r"\bissues?\b", README, re.IGNORECASE)


def test_no_page_of_the_docs_or_the_studies_speaks_of_the_issue_tracker():
    """Users read the docs and the studies' records as well: they talk of targets, not of issues or their items."""
    pages = [*REPO.glob("docs/**/*.md"), *REPO.glob("experiments/**/*.md"), *REPO.glob("agents/**/*.md")]
    said = [
        f"{p.relative_to(REPO)}: {m.group(0)!r}"
        for p in pages
        for m in re.finditer(r"\bissues?\b|\bitems? \d", p.read_text(), re.IGNORECASE)
    ]
    assert len(pages) > 20 and not said
