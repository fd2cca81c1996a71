"""Verification-only solvers and reference solutions, imported by the tests and benchmarks.

``rigid_flap`` (a rigid hinged blade with a flap spring, the reference physical system),
``time_marching`` (the periodic response by time marching and shooting, the cross-check of the
temporal finite elements), ``analytical`` (closed-form solutions the tests compare with).
"""
