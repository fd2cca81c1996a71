"""Rotating modes of the BO-105 blade: Table 1, matrix properties, devices, modal basis."""

import numpy as np
import pytest

from aeroelastic import StiffnessSchedule, modal_basis, natural_modes
from aeroelastic.app.paper import paper_tables
from aeroelastic.structure.assembly import assemble_blade
from aeroelastic.structure.fe_convergence import fe_convergence
from aeroelastic.structure.modes import ModeSelectionError

# Table 1 of the paper (per rev), by kind
TABLE1 = paper_tables()["table1"]["frequencies_per_rev"]


def by_kind(ds, kind):
    return ds.frequency.values[ds.kind.values == kind]


def test_table1_frequencies_five_elements(bo105):
    ds = natural_modes(bo105, n_elements=5)
    assert sorted(ds.kind.values) == sorted(["flap"] * 4 + ["lag"] * 4 + ["torsion"] * 2)
    # the tolerances: 0.5 % flap and lag, 1.5 % torsion (k_m is not in Table 1 and was
    # fitted to the first torsion mode, docs/model.md §2)
    for kind, rtol in (("flap", 5e-3), ("lag", 5e-3), ("torsion", 1.5e-2)):
        np.testing.assert_allclose(by_kind(ds, kind), TABLE1[kind], rtol=rtol, err_msg=kind)
    # docs/model.md §2 measured these with an independent model: agreement to its printed digits
    # (half a unit of the fifth significant digit)
    np.testing.assert_allclose(by_kind(ds, "flap"), [1.1469, 3.3993, 7.4471, 13.342], atol=6e-4)
    np.testing.assert_allclose(by_kind(ds, "lag"), [0.7500, 4.3635, 10.9632, 20.6528], atol=6e-5)
    np.testing.assert_allclose(by_kind(ds, "torsion"), [4.590, 13.68], atol=6e-3)


def test_dataset_is_labelled(bo105):
    ds = natural_modes(bo105, r=np.linspace(0.04, 1.0, 9))
    for name in list(ds.variables):
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    assert ds.frequency.attrs["units"] == "1/rev"
    assert ds.sizes == {"mode": 10, "r": 9, "dof_kind": 3}
    assert np.all(np.diff(ds.frequency.values) > 0)
    np.testing.assert_allclose(ds.energy_fraction.sum("dof_kind"), 1.0, rtol=1e-12)
    # clamped at the hub offset; dominant tip displacement positive
    assert np.all(ds.w.isel(r=0) == 0) and np.all(ds.phi.isel(r=0) == 0)
    tip = {"flap": ds.w, "lag": ds.v, "torsion": ds.phi}
    for m in range(10):
        assert tip[str(ds.kind[m].values)].isel(mode=m, r=-1) > 0
    with pytest.raises(ValueError, match="n_modes = 31"):
        natural_modes(bo105, n_modes=31)


@pytest.mark.parametrize("n", [5, 19])
def test_matrix_properties(n, bo105):
    model = assemble_blade(bo105, n_elements=n)
    k, m = model.stiffness, model.mass
    # symmetric to round-off, positive definite (Cholesky succeeds)
    np.testing.assert_allclose(k, k.T, atol=1e-13 * np.abs(k).max())
    np.testing.assert_allclose(m, m.T, atol=1e-16)
    np.linalg.cholesky(k)
    np.linalg.cholesky(m)
    basis = modal_basis(bo105, mesh=model.mesh)
    # mass-normalised and orthogonal; Φᵀ K Φ = diag(ω²): round-off of eigh (1e-10)
    np.testing.assert_allclose(basis.modal_mass, np.eye(10), atol=1e-10)
    np.testing.assert_allclose(basis.modal_stiffness, np.diag(basis.frequency**2), atol=1e-8)


def test_modal_basis_selects_counts_per_kind(bo105):
    basis = modal_basis(bo105)
    assert basis.kind.count("flap") == 4 and basis.kind.count("lag") == 4
    assert basis.kind.count("torsion") == 2
    assert basis.shapes.shape == (30, 10)  # Sec. IV.B: 30 DOF with five elements
    small = modal_basis(bo105, counts={"flap": 2, "lag": 2, "torsion": 2})  # Appendix basis
    assert small.label == ("lag 1", "flap 1", "flap 2", "lag 2", "torsion 1", "torsion 2")
    big = modal_basis(bo105, counts={"flap": 5})
    assert big.label[-1] == "flap 5" and big.n_modes == 5
    with pytest.raises(
        ModeSelectionError, match=r"counts\['flap'\] = 11: the 5-element model has only 10"
    ):
        modal_basis(bo105, counts={"flap": 11})
    with pytest.raises(ModeSelectionError, match="unknown kind"):
        modal_basis(bo105, counts={"pitch": 1})


def test_device_projection_and_periodic_stiffness(bo105):
    basis = modal_basis(bo105)
    model = basis.model
    phi = basis.shapes
    # G_d = Φᵀ K_d^unit Φ; the flap device acts on flap modes only (no flap-lag coupling at θ = 0)
    for d in range(3):
        np.testing.assert_allclose(basis.device_projection[d], phi.T @ model.device_unit[d] @ phi)
    flap = np.array([k == "flap" for k in basis.kind])
    assert np.abs(basis.device_projection[0][~flap][:, ~flap]).max() < 1e-12
    # Table 3's schedule; at each ψ the modal stiffness equals the projection of the FE
    # stiffness with the devices at K(ψ) (linearity, to round-off)
    schedule = StiffnessSchedule.from_amplitude_phase(
        {"flap": {2: (0.184, 44.4), 3: (0.471, 140.8)}}
    )
    psi = np.linspace(0.0, 2 * np.pi, 13)
    dk = basis.device_stiffness(schedule, psi)
    assert dk.shape == (13, 10, 10)
    ratio = schedule.stiffness_ratio(psi)
    for i in range(psi.size):
        k_psi = model.structural_stiffness + np.tensordot(ratio[:, i], model.device_unit, axes=1)
        np.testing.assert_allclose(basis.modal_stiffness + dk[i], phi.T @ k_psi @ phi, atol=1e-9)


def test_schedule_matches_eq5():
    schedule = StiffnessSchedule.from_amplitude_phase(
        {"flap": {2: (0.184, 44.4), 3: (0.471, 140.8)}, "lag": {2: (0.368, 33.4)}}
    )
    psi = np.linspace(0, 2 * np.pi, 37)
    eq5 = 0.184 * np.sin(2 * psi + np.deg2rad(44.4)) + 0.471 * np.sin(3 * psi + np.deg2rad(140.8))
    np.testing.assert_allclose(schedule.delta(psi)[0], eq5, atol=1e-15)
    np.testing.assert_allclose(schedule.delta(psi)[2], 0.0)
    amplitude, phase = schedule.amplitude_phase()
    np.testing.assert_allclose(amplitude[0], [0.184, 0.471], rtol=1e-14)
    np.testing.assert_allclose(phase[0], [44.4, 140.8], rtol=1e-13)
    # Fig. 10: the Table 3 flap stiffness stays between 35 % and 160 % of K̄ (read from the
    # figure, so 3 % points)
    ratio = schedule.stiffness_ratio(np.linspace(0, 2 * np.pi, 3601))[0]
    assert abs(ratio.min() - 0.35) < 0.03 and abs(ratio.max() - 1.60) < 0.03
    assert np.all(StiffnessSchedule.baseline().delta(psi) == 0.0)
    # conventions.md: ΔK sin(nψ + φ) has cos part ΔK sin φ and sin part ΔK cos φ
    parts = StiffnessSchedule.from_parts(
        {"lag": {2: (0.368 * np.sin(np.deg2rad(33.4)), 0.368 * np.cos(np.deg2rad(33.4)))}}
    )
    np.testing.assert_allclose(parts.delta(psi)[1], schedule.delta(psi)[1], atol=1e-15)
    with pytest.raises(ValueError, match="coefficients shape"):
        StiffnessSchedule((2,), np.zeros((3, 2, 2)))
    with pytest.raises(ValueError, match="harmonics"):
        StiffnessSchedule((0,), np.zeros((3, 1, 2)))
    with pytest.raises(ValueError, match="unknown"):
        StiffnessSchedule.from_amplitude_phase({"pitch": {2: (0.1, 0.0)}})


def test_shapes_at_matches_dataset_and_derivatives(bo105):
    basis = modal_basis(bo105)
    r = np.linspace(0.04, 1.0, 97)
    s = basis.shapes_at(r)
    ds = natural_modes(bo105, r=r)
    order = [list(ds.label.values).index(lab) for lab in basis.label]
    np.testing.assert_allclose(s.w, ds.w.values[order].T, atol=1e-14)
    np.testing.assert_allclose(s.phi, ds.phi.values[order].T, atol=1e-14)
    # each derivative against a central difference of the quantity, at stations inside the
    # elements (w'' jumps at the nodes): the error δ² f'''/6 + ε f/δ is ~1e-9 of the values
    nodes = basis.mesh.nodes
    x = np.random.default_rng(3).uniform(0.04, 1.0, 200)
    x = x[np.min(np.abs(x[:, None] - nodes[None, :]), axis=1) > 1e-3]
    delta = 1e-5
    at, up, down = basis.shapes_at(x), basis.shapes_at(x + delta), basis.shapes_at(x - delta)
    pairs = (("w", "w_r"), ("w_r", "w_rr"), ("v", "v_r"), ("v_r", "v_rr"), ("phi", "phi_r"))
    for value, slope in pairs:
        fd = (getattr(up, value) - getattr(down, value)) / (2 * delta)
        scale = np.abs(getattr(at, slope)).max()
        np.testing.assert_allclose(getattr(at, slope), fd, atol=1e-7 * scale, err_msg=slope)


def test_device_stiffness_raises_frequencies_monotonically(bo105):
    scales = [0.0, 0.5, 1.0, 2.0, 4.0]
    for d, kind in enumerate(("flap", "lag", "torsion")):
        factors = [1.0, 1.0, 1.0]
        freqs = []
        for s in scales:
            factors[d] = s
            freqs.append(
                by_kind(natural_modes(bo105.scaled_devices(*factors), n_modes=None), kind)[:4]
            )
        freqs = np.array(freqs)
        # Rayleigh: adding a positive semi-definite stiffness cannot lower any eigenvalue; the
        # first mode of that kind must rise strictly (the device strains it)
        assert np.all(np.diff(freqs, axis=0) >= -1e-12), kind
        assert np.all(np.diff(freqs[:, 0]) > 0), kind


def test_softened_flexure_without_devices_lowers_frequencies(bo105):
    base = natural_modes(bo105)
    soft = natural_modes(bo105.scaled_devices(0.0, 0.0, 0.0))
    assert list(base.label.values) == list(soft.label.values)
    # the devices restore what the 70 % flexure removes: without them every mode is lower
    assert np.all(soft.frequency.values < base.frequency.values)
    uniform = natural_modes(bo105.uniform_blade(), n_elements=19)
    # docs/model.md §1: the uniform blade (no softening, no devices) gives nearly Table 1 (its
    # figures are converged ones: test_fem_beam's collocation gives the same); 1e-4 covers their
    # five printed digits and the 19-element error of the fourth modes (~7e-5)
    np.testing.assert_allclose(
        by_kind(uniform, "flap"), [1.1468, 3.4037, 7.4878, 13.472], rtol=1e-4
    )
    np.testing.assert_allclose(by_kind(uniform, "lag"), [0.7500, 4.3700, 11.035, 20.889], rtol=1e-4)
    # ... while the softened flexure alone is below both
    uniform5 = natural_modes(bo105.uniform_blade())
    assert np.all(soft.frequency.values < uniform5.frequency.values)


def test_twice_torsion_device_raises_torsion_frequency(bo105):
    # Table 5c's rotor: 2 K̄_φ stiffens torsion only
    base = natural_modes(bo105)
    double = natural_modes(bo105.scaled_devices(torsion=2.0))
    change = double.frequency.values / base.frequency.values - 1
    torsion = base.kind.values == "torsion"
    # the others are untouched up to the round-off of eigh (1e-10)
    assert np.all(change[torsion] > 1e-3) and np.all(np.abs(change[~torsion]) < 1e-10)


def test_fe_convergence_5_to_19_elements(bo105):
    ds = fe_convergence(bo105)
    assert list(ds.n_elements.values) == [5, 7, 9, 11, 13, 15, 17, 19]
    assert ds.frequency.dims == ("n_elements", "mode") and ds.w.dims == ("n_elements", "mode", "r")
    # Sec. IV.B, Fig. 5: the first ten frequencies change by less than 1.5 % from 5 to 19 elements
    assert np.abs(ds.relative_change).max() < 0.015
    # and converge: successive changes shrink (monotone refinement of the outboard elements)
    step = np.abs(np.diff(ds.frequency.values, axis=0))
    assert np.all(step[-1] <= step[0])
    # Figs. 6-7: the mode shapes barely change (mass-normalised): at most 2.5 % of the tip
    # value for flap 4, 0.7 % for torsion 2, less for the lower modes; 3 % bound
    for q, kinds in (("w", "flap"), ("phi", "torsion")):
        sel = ds[q].where(ds.kind == kinds, drop=True)
        tip = np.abs(sel.isel(n_elements=0, r=-1))
        change = np.abs(sel - sel.isel(n_elements=0)).max(("n_elements", "r")) / tip
        assert float(change.max()) < 0.03
