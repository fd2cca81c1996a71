"""Step 1, the structure: rotor file, blade finite elements, root devices, rotating modes.

``rotor`` (the validated rotor file) → ``mesh`` (elements and section properties) →
``beam_element`` and ``assembly`` (the 11-DOF element, global matrices) with ``devices`` (the
discrete root springs of Eqs. 1–5, their schedules K(ψ), ``schedule_file``) → ``modes``
(rotating coupled modes, the modal basis; ``fe_convergence`` their mesh study).
"""
