"""Step 2, the aerodynamics: blade-element section loads and the inflow models.

``sections`` (quasi-steady section loads with the elastic motion in the velocities);
``momentum`` (Glauert's momentum theory) and ``inflow`` (the inflow-model interface, uniform
and Drees, resolved by name); ``free_wake`` (the free-vortex wake as an inflow model: the one
module of ``aeroelastic`` that imports ``wake``) and ``free_wake_coupling`` (its outer
iteration with the trimmed response).
"""
