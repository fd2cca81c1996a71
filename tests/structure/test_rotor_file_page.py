"""docs/rotor_file.md holds the key tables generated from the rotor file's declarations, and a
`[wake]` key table that matches ``WakeSettings``."""

import dataclasses
import re
import tomllib
from pathlib import Path

import pytest

from aeroelastic.structure.rotor import key_tables_markdown
from wake.errors import WakeInputError
from wake.settings import WakeSettings

ROOT = next(p for p in Path(__file__).resolve().parents if (p / "pyproject.toml").is_file())


def test_the_rotor_file_page_lists_every_key_as_declared():
    # docs/rotor_file.md's key tables are generated from the declarations (units, ranges,
    # the reason for each bound): the page must hold them as they are
    page = (ROOT / "docs" / "rotor_file.md").read_text(encoding="utf-8")
    assert key_tables_markdown() in page


def wake_key_rows():
    """The rows of docs/rotor_file.md's `[wake]` key table: {key: (default, allowed, unit)}."""
    page = (ROOT / "docs" / "rotor_file.md").read_text(encoding="utf-8")
    table = page.split("### `[wake]` keys")[1].split("\n### ")[0]
    rows = [line for line in table.splitlines() if line.startswith("| `")]
    cells = [[c.strip() for c in row.strip("|").split(" | ")] for row in rows]
    return {c[0].strip("`"): (c[1], c[2], c[3]) for c in cells}


def _outside(bound, integer, above):
    """A value just beyond an interval's bound (the next integer for an integer key)."""
    step = 1 if integer else 1e-9 * max(1.0, abs(bound))
    return bound + step if above else bound - step


def test_the_wake_key_table_lists_every_setting_with_its_default_and_range():
    # the table is written by hand from wake/settings.py's docstring: it must list exactly the
    # dataclass's fields, in order, with their defaults, and each closed or open bound it
    # states and each choice it lists must be what WakeSettings accepts and refuses
    rows = wake_key_rows()
    fields = dataclasses.fields(WakeSettings)
    assert list(rows) == [f.name for f in fields]
    for f in fields:
        default, allowed, _ = rows[f.name]
        if f.default is None:
            assert default.startswith("omitted"), f.name
        else:
            assert tomllib.loads(f"v = {default.strip('`')}")["v"] == f.default, f.name
        interval = re.fullmatch(r"(integer )?([\[(])([-\d.e]+), ([-\d.e]+)([\])])", allowed)
        choices = re.findall(r'`"([^"]+)"`', allowed)
        if interval:
            integer, left, lo, hi, right = interval.groups()
            lo, hi = (int(v) if integer else float(v) for v in (lo, hi))
            for bound, closed, above in ((lo, left == "[", False), (hi, right == "]", True)):
                if closed:
                    WakeSettings(**{f.name: bound})
                else:
                    with pytest.raises(WakeInputError, match=f.name):
                        WakeSettings(**{f.name: bound})
                with pytest.raises(WakeInputError, match=f.name):
                    WakeSettings(**{f.name: _outside(bound, integer, above)})
        elif choices:
            with pytest.raises(WakeInputError, match=f.name) as error:
                WakeSettings(**{f.name: "bogus"})
            allowed_by_code = str(error.value).split("is not one of ")[1].split(", ")
            assert choices == allowed_by_code, f.name
        elif allowed == "`true`, `false`":
            assert isinstance(f.default, bool) or f.name == "progress", f.name
        else:  # a bound set by another key
            assert f.name == "convergence_turns" and allowed == "(0, `n_free_turns`]"
