"""The application layer: the paper's studies, its numbers, the figures, the command line.

``paper`` (the paper's tables), ``studies`` (its Sec. IV studies as resumable sweeps),
``reproduce`` (every study in one run, with ``paper_comparison``'s tables beside the paper's
and ``report.md``), ``plots`` and ``wake_plots`` (figures), ``cli`` (``rotorvib``).
"""
