"""The package version: the one place it is written (``pyproject.toml`` reads it from here).

The study runner's case keys include it (``aeroelastic.app.studies.runner.Case.key``), so that a
resumed study never takes a case computed by another model: a change of a default that moves
results (0.2.0: the near wake's shed vorticity on, the inboard wake distributed below
μ = 0.24, the inexact inner solves of the free-wake coupling) raises it.
"""

__version__ = "0.2.0"
