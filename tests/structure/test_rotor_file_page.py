"""docs/rotor_file.md holds the key tables generated from the rotor file's declarations."""

from pathlib import Path

from aeroelastic.structure.rotor import key_tables_markdown

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())


def test_the_rotor_file_page_lists_every_key_as_declared():
    # docs/rotor_file.md's key tables are generated from the declarations (units, ranges,
    # the reason for each bound): the page must hold them as they are
    page = (ROOT / "docs" / "rotor_file.md").read_text(encoding="utf-8")
    assert key_tables_markdown() in page
