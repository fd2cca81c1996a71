"""The reference paper's published numbers (Tables 1–7, A1–A2, Figs. 9–18 as read from the text).

One place for them: ``data/reference/paper_tables.toml``, a transcription of the paper's tables
with notes where the PDF extraction was doubtful. The CLI, the validation record and the
notebooks print rotorvib's results beside these.
"""

from __future__ import annotations

import tomllib
from functools import cache
from pathlib import Path

PAPER_TABLES = Path(__file__).parents[1] / "data" / "reference" / "paper_tables.toml"


@cache
def paper_tables():
    """The transcribed tables as a nested dict (read once per process)."""
    with PAPER_TABLES.open("rb") as f:
        return tomllib.load(f)


def table1_frequencies():
    """Table 1 rotating natural frequencies (/rev) by mode label: 'flap 1' … 'torsion 2'."""
    freqs = paper_tables()["table1"]["frequencies_per_rev"]
    return {f"{kind} {i + 1}": f for kind, values in freqs.items() for i, f in enumerate(values)}


def paper_hub_vibration(mu, inflow):
    """The paper's baseline N_b/rev hub vibration for a flight case, if it published one.

    Returns
    -------
    dict or None
        ``{"table": name, "percent": {component: value}, "Fz0_lb": ..., "Mz0_ftlb": ...}`` for
        μ = 0.30 with the free wake (Table 2a) or μ = 0.35 with Drees inflow (Table A2, two
        modes of each kind); None otherwise.
    """
    tables = paper_tables()
    if abs(mu - 0.30) < 1e-9 and inflow == "free-wake":
        t = tables["table2a"]
        percent = {c: t[c] for c in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")}
        return {
            "table": "Table 2a",
            "percent": percent,
            "Fz0_lb": t["Fz0_lb"],
            "Mz0_ftlb": t["Mz0_ftlb"],
        }
    if abs(mu - 0.35) < 1e-9 and inflow == "drees":
        t = tables["tableA2"]
        percent = dict(zip(t["components"], t["baseline"], strict=True))
        return {
            "table": "Table A2 (2 flap, 2 lag, 2 torsion modes)",
            "percent": percent,
            "Fz0_lb": t["Fz0_lb"],
            "Mz0_ftlb": t["M0_ftlb"],
        }
    return None


#: The inflow model of the paper's Sec. IV.C (Tables 2–7, Figs. 9–18).
PAPER_INFLOW = "free-wake"


def inflow_note(inflow, fixed=None):
    """One line that says which inflow model a result used, and whether it is the paper's.

    Parameters
    ----------
    inflow : str
        The model asked for.
    fixed : str, optional
        The model a study always uses (the paper's own Drees cases of Sec. IV.B), or
        ``"none"`` for a structural study.
    """
    if fixed == "none":
        return "no inflow: structural dynamics only"
    if fixed is not None:
        return f"{fixed.capitalize()} inflow, as the paper's Sec. IV.B (fixed for this study)"
    if inflow == PAPER_INFLOW:
        return "free-wake inflow, as the paper's Sec. IV.C"
    return f"{inflow.capitalize()} inflow stand-in for the paper's free wake"
