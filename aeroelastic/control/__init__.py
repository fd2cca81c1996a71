"""Step 6, the control: optimal multicyclic device stiffness (the paper's Eqs. 8–11).

``inputs`` (the harmonic inputs and their schedule), ``law`` (the transfer matrix T, the
quadratic index, the optimal input), ``optimize`` (identify, optimise, iterate), ``dataset``
(its labelled result).
"""
