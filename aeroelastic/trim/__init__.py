"""Step 5, the trim: vehicle equilibrium around the periodic response, and ``solve``.

``vehicle`` (the equilibrium of main rotor, tail rotor, tail and fuselage), ``newton`` (the
trim's Newton iteration), ``coupled`` (the response inside the trim), ``solve`` (the whole
chain: rotor → modes → coupled trim with its inflow model → labelled Dataset).
"""
