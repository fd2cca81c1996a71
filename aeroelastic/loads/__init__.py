"""Step 4, the loads: force summation at the blade root, transfer to the hub, harmonics.

``root_loads`` (span integrals of the distributed loads), ``hub_loads`` (rotating → hub frame,
sum over the blades, the N_b/rev vibration metric), ``harmonics`` (Fourier analysis on the
uniform azimuth grid).
"""
