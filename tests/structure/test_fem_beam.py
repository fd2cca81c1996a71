"""Blade finite elements against exact and independent solutions of beam theory."""

import numpy as np
import pytest

from aeroelastic.reference.analytical import cantilever_roots, rotating_beam_frequencies
from aeroelastic.structure.assembly import assemble_blade, interpolation_matrices
from aeroelastic.structure.beam_element import element_matrices, hermite, lagrange_quadratic
from aeroelastic.structure.mesh import BladeMesh, blade_mesh
from aeroelastic.structure.modes import natural_modes


def uniform(rotor, e=0.0, flap=None, lag=None, torsion=None, km=None):
    """A uniform blade without devices; the (zero) device node moved to the tip for any mesh."""
    b = rotor.blade
    return rotor.uniform_blade().with_changes(
        main_rotor={"hub_offset_nd": e},
        devices={"location_nd": 1.0},
        flexure={"outer_radius_nd": 1.0},
        blade={
            "flap_stiffness_nd": flap or b.flap_stiffness_nd,
            "lag_stiffness_nd": lag or b.lag_stiffness_nd,
            "torsion_stiffness_nd": torsion or b.torsion_stiffness_nd,
            "polar_radius_of_gyration_nd": km or b.polar_radius_of_gyration_nd,
        },
    )


def kind_frequencies(ds, kind, n):
    return ds.frequency.values[ds.kind.values == kind][:n]


# ------------------------------------------------------------------ shape functions
def test_shape_functions_interpolate_nodal_values():
    xi = np.array([0.0, 0.5, 1.0])
    h = 0.3
    n, dn, _ = hermite(xi, h)
    ell, dell = lagrange_quadratic(xi, h)
    # Kronecker-delta property at the nodes (exact arithmetic up to round-off)
    np.testing.assert_allclose(n[[0, 2]][:, [0, 2]], np.eye(2), atol=1e-14)
    np.testing.assert_allclose(dn[[0, 2]][:, [1, 3]], np.eye(2), atol=1e-14)
    np.testing.assert_allclose(ell, np.eye(3), atol=1e-14)
    # a cubic and a quadratic are reproduced exactly, derivatives included
    xs = np.linspace(0, 1, 7)
    n, dn, ddn = hermite(xs, h)
    f = lambda r: 2 + r - 3 * r**2 + 5 * r**3  # noqa: E731
    df = lambda r: 1 - 6 * r + 15 * r**2  # noqa: E731
    ddf = lambda r: -6 + 30 * r  # noqa: E731
    nodal = np.array([f(0), df(0), f(h), df(h)])
    np.testing.assert_allclose(n @ nodal, f(xs * h), atol=1e-13)
    np.testing.assert_allclose(dn @ nodal, df(xs * h), atol=1e-12)
    np.testing.assert_allclose(ddn @ nodal, ddf(xs * h), atol=1e-11)
    ell, dell = lagrange_quadratic(xs, h)
    g = lambda r: 1 - 2 * r + 4 * r**2  # noqa: E731
    np.testing.assert_allclose(ell @ [g(0), g(h / 2), g(h)], g(xs * h), atol=1e-13)
    np.testing.assert_allclose(dell @ [g(0), g(h / 2), g(h)], -2 + 8 * xs * h, atol=1e-12)


def test_element_matrices_symmetric_and_mass_exact(bo105):
    k, m = element_matrices(bo105, np.array([0.04, 0.2, 0.6, 1.0]))
    # symmetry to round-off: the energies are quadratic forms
    np.testing.assert_allclose(k, np.swapaxes(k, 1, 2), atol=1e-14)
    np.testing.assert_allclose(m, np.swapaxes(m, 1, 2), atol=1e-16)
    # consistent Hermite mass matrix of a uniform element (textbook, m h / 420 [156 22h 54 −13h..])
    h = 0.4
    ref = (h / 420) * np.array(
        [
            [156, 22 * h, 54, -13 * h],
            [22 * h, 4 * h * h, 13 * h, -3 * h * h],
            [54, 13 * h, 156, -22 * h],
            [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
        ]
    )
    np.testing.assert_allclose(m[1, :4, :4], ref, rtol=1e-12)  # exact quadrature of degree 6
    np.testing.assert_allclose(m[1, 4:8, 4:8], ref, rtol=1e-12)


# ------------------------------------------------------------------ meshes
def test_paper_mesh_five_elements(bo105):
    nodes = blade_mesh(bo105, 5).nodes
    # Sec. IV.B and docs/model.md §1: flexure element 0.04-0.20 R, then four equal elements
    np.testing.assert_allclose(nodes, [0.04, 0.2, 0.4, 0.6, 0.8, 1.0], atol=1e-15)


@pytest.mark.parametrize("n", [5, 7, 9, 11, 13, 15, 17, 19])
def test_meshes_keep_device_node_and_refine_toward_root(n, bo105):
    mesh = blade_mesh(bo105, n)
    assert mesh.n_elements == n and mesh.n_dof == 6 * n
    assert np.isclose(mesh.nodes, 0.2, atol=1e-12).any()  # device node
    h = mesh.element_lengths
    outboard = h[mesh.nodes[:-1] >= 0.2 - 1e-12]
    assert np.all(np.diff(outboard) >= -1e-12)  # element length grows toward the tip
    if n > 5:
        assert h[0] < 0.16 and outboard[0] < outboard[-1]


def test_mesh_with_device_off_the_flexure_end(bo105):
    rotor = bo105.with_changes(devices={"location_nd": 0.3})
    mesh = blade_mesh(rotor, 6)
    assert np.isclose(mesh.nodes, 0.2).any() and np.isclose(mesh.nodes, 0.3).any()
    assert_mesh_dofs_consistent(mesh)


def assert_mesh_dofs_consistent(mesh):
    dmap = mesh.dof_map
    free = dmap[dmap >= 0]
    # each free DOF shared by at most two elements and every DOF used
    assert set(free.tolist()) == set(range(mesh.n_dof))
    assert np.bincount(free).max() <= 2


# ------------------------------------------------------------------ exact solutions
def test_non_rotating_cantilever_exact_bending_and_torsion(bo105):
    rotor = uniform(bo105)
    ds = natural_modes(rotor, mesh=BladeMesh(np.linspace(0, 1, 21)), n_modes=None, rotating=False)
    b = rotor.blade
    roots = cantilever_roots(4)
    exact = {
        "flap": roots**2 * np.sqrt(b.flap_stiffness_nd),
        "lag": roots**2 * np.sqrt(b.lag_stiffness_nd),
        "torsion": (2 * np.arange(1, 5) - 1)
        * np.pi
        / 2
        * np.sqrt(b.torsion_stiffness_nd)
        / b.polar_radius_of_gyration_nd,
    }
    for kind, ref in exact.items():
        # 1e-4: the tolerance; 20 elements give 6e-5 on the fourth mode (h^4 error)
        np.testing.assert_allclose(kind_frequencies(ds, kind, 4), ref, rtol=1e-4, err_msg=kind)


def test_frequency_error_converges_at_fourth_order(bo105):
    rotor = uniform(bo105)
    b = rotor.blade
    ref = cantilever_roots(3)[-1] ** 2 * np.sqrt(b.flap_stiffness_nd)
    ref_t = 2.5 * np.pi * np.sqrt(b.torsion_stiffness_nd) / b.polar_radius_of_gyration_nd
    errors = []
    for n in (8, 16):
        ds = natural_modes(
            rotor, mesh=BladeMesh(np.linspace(0, 1, n + 1)), n_modes=None, rotating=False
        )
        errors.append(
            [
                kind_frequencies(ds, "flap", 3)[-1] / ref - 1,
                kind_frequencies(ds, "torsion", 3)[-1] / ref_t - 1,
            ]
        )
    ratio = np.array(errors[0]) / np.array(errors[1])
    # Hermite cubic bending and quadratic torsion both converge as h^4 in the eigenvalue:
    # halving h divides the error by 16 (asymptotically; 12-20 allows the pre-asymptotic range)
    assert np.all((ratio > 12) & (ratio < 20)), ratio


# Rotation parameter λ² = m Ω² L⁴ / EI and the first flap frequency ω / √(EI / m L⁴) of the
# uniform rotating cantilever without hub offset: the values commonly quoted from Wright, Smith,
# Thresher & Wang (1982, J. Appl. Mech. 49:197). They were not read from the paper itself here
# (not available); the test relies on the independent collocation solution, which agrees with
# these numbers to all five digits printed.
WRIGHT_FIRST_FLAP = {1: 3.6816, 2: 4.1373, 3: 4.7973, 4: 5.5850, 6: 7.3604, 8: 9.2568, 12: 13.1702}


@pytest.mark.parametrize("lam", sorted(WRIGHT_FIRST_FLAP))
def test_rotating_uniform_cantilever_flap(lam, bo105):
    ei = 1.0 / lam**2  # EI / (m0 Ω² R⁴) with L = R, e = 0
    rotor = uniform(bo105, flap=ei)
    ds = natural_modes(rotor, mesh=BladeMesh(np.linspace(0, 1, 25)), n_modes=None)
    fe = kind_frequencies(ds, "flap", 3)
    ref = rotating_beam_frequencies(ei, n_modes=3)
    # 1.5e-5: 24 elements give at most 8e-6 on the third mode (h^4 error, measured over
    # λ = 1-12); the collocation reference is accurate to ~1e-7
    np.testing.assert_allclose(fe, ref, rtol=1e-5)
    # the quoted table: half a unit of its last printed digit (5e-5) plus the FE error of the
    # first mode (1e-6 relative, 1.3e-5 at λ = 12); measured at most 4.7e-5
    assert abs(fe[0] * lam - WRIGHT_FIRST_FLAP[lam]) < 7e-5


def test_rotating_blade_with_hub_offset_flap_and_lag(bo105):
    # the BO-105 uniform blade with its 0.04 R offset: tension from the axis, span from e
    b = bo105.blade
    rotor = uniform(bo105, e=0.04)
    mesh = BladeMesh(np.linspace(0.04, 1.0, 25))
    ds = natural_modes(rotor, mesh=mesh, n_modes=None)
    for kind, ei, lag in (("flap", b.flap_stiffness_nd, False), ("lag", b.lag_stiffness_nd, True)):
        ref = rotating_beam_frequencies(ei, e=0.04, lag=lag)
        # 4e-5: 24 elements leave an h^4 error of 2.8e-5 on the fourth mode
        np.testing.assert_allclose(kind_frequencies(ds, kind, 4), ref, rtol=4e-5, err_msg=kind)


def test_lag_flap_relation_for_equal_stiffness(bo105):
    # equal flap and lag stiffness: the lag equation is the flap one minus m v², so
    # ω_lag² = ω_flap² − 1 (per rev) exactly, mode by mode
    rotor = uniform(bo105, e=0.04, lag=bo105.blade.flap_stiffness_nd)
    ds = natural_modes(rotor, mesh=BladeMesh(np.linspace(0.04, 1.0, 13)), n_modes=None)
    flap = ds.frequency.values[ds.kind.values == "flap"]
    lag = ds.frequency.values[ds.kind.values == "lag"]
    np.testing.assert_allclose(lag**2 + 1.0, flap**2, rtol=1e-10)  # round-off of eigh


def test_rotating_torsion_adds_propeller_moment(bo105):
    # uniform blade, k_m1 = 0: ω_φ² = ω_φ,nonrot² + 1 (the propeller moment m k_m² Ω² φ)
    rotor = uniform(bo105)
    mesh = BladeMesh(np.linspace(0, 1, 11))
    rot = kind_frequencies(natural_modes(rotor, mesh=mesh, n_modes=None), "torsion", 3)
    still = kind_frequencies(
        natural_modes(rotor, mesh=mesh, n_modes=None, rotating=False), "torsion", 3
    )
    np.testing.assert_allclose(rot**2, still**2 + 1.0, rtol=1e-12)  # exact in the FE model
    # with k_m1 = k_m / √2 the term vanishes (k_m2² − k_m1² = 0)
    half = rotor.with_changes(
        blade={
            "flatwise_radius_of_gyration_nd": rotor.blade.polar_radius_of_gyration_nd / np.sqrt(2)
        }
    )
    np.testing.assert_allclose(
        kind_frequencies(natural_modes(half, mesh=mesh, n_modes=None), "torsion", 3),
        still,
        rtol=1e-12,
    )


def test_pretwist_couples_flap_and_lag(bo105):
    # docs/model.md §2: −8° linear structural pretwist moves lag 4 by about −0.7 %, others < 0.15 %
    twisted = bo105.with_changes(blade={"structural_pretwist_deg": -8.0})
    base = natural_modes(bo105)
    tw = natural_modes(twisted)
    assert list(base.label.values) == list(tw.label.values)
    change = tw.frequency.values / base.frequency.values - 1
    lag4 = list(base.label.values).index("lag 4")
    # tolerance 0.1 % points: docs/model.md §2 quotes the figures to two digits
    assert abs(change[lag4] + 0.007) < 1e-3
    assert np.all(np.abs(np.delete(change, lag4)) < 0.0015)
    # the coupled modes mix flap and lag energy; without twist they do not mix at all
    assert tw.energy_fraction.sel(dof_kind="flap")[lag4] > 1e-3
    assert base.energy_fraction.sel(dof_kind="flap")[lag4] < 1e-12
    # the sign of the twist does not change frequencies (v -> −v symmetry)
    pos = natural_modes(bo105.with_changes(blade={"structural_pretwist_deg": 8.0}))
    # θ(r) changes sign everywhere and only the coupling sin θ cos θ is odd: equal to round-off
    np.testing.assert_allclose(pos.frequency.values, tw.frequency.values, rtol=1e-9)


# ------------------------------------------------------------------ devices, Eqs. (1)-(4)
def test_device_stiffness_is_spring_energy_of_eq1(bo105):
    model = assemble_blade(bo105, n_elements=5)
    mesh = model.mesh
    rng = np.random.default_rng(1)
    x = rng.standard_normal(mesh.n_dof)
    kbar = bo105.device_stiffness_nd
    alpha, ed = bo105.device_geometry_nd["flap"]
    w, wr = x[mesh.node_dof(0.2, "w")], x[mesh.node_dof(0.2, "w_r")]
    v, vr = x[mesh.node_dof(0.2, "v")], x[mesh.node_dof(0.2, "v_r")]
    phi = x[mesh.node_dof(0.2, "phi")]
    dl_w = -w * np.sin(alpha) - ed * wr * np.cos(alpha)  # Eq. (1)
    dl_v = -v * np.sin(alpha) - ed * vr * np.cos(alpha)  # Eq. (2)
    energies = [kbar["flap"] * dl_w**2, kbar["lag"] * dl_v**2, kbar["torsion"] * phi**2]
    for d, energy in enumerate(energies):
        # x^T K_d x = K ΔL² (twice the spring energy), to round-off
        assert np.isclose(x @ model.device_unit[d] @ x, energy, rtol=1e-12)
    assert np.allclose(model.stiffness, model.structural_stiffness + model.device_unit.sum(0))


def test_interpolation_matrices_reproduce_nodal_values(bo105):
    mesh = blade_mesh(bo105, 5)
    x = np.random.default_rng(2).standard_normal(mesh.n_dof)
    mats = interpolation_matrices(mesh, mesh.nodes)
    assert np.allclose(mats["w"][0] @ x, 0.0) and np.allclose(mats["w_r"][0] @ x, 0.0)  # clamped
    for i, r in enumerate(mesh.nodes[1:], start=1):
        for q in ("w", "w_r", "v", "v_r", "phi"):
            assert np.isclose(mats[q][i] @ x, x[mesh.node_dof(r, q)], atol=1e-12)
    with pytest.raises(ValueError, match="outside the elastic span"):
        interpolation_matrices(mesh, [0.01])


def test_mesh_bad_input(bo105):
    with pytest.raises(ValueError, match=r"n_elements = 1: need at least 2 elements"):
        blade_mesh(bo105, 1)
    with pytest.raises(ValueError, match=r"n_elements = 5.0: expected an integer"):
        blade_mesh(bo105, 5.0)
    with pytest.raises(ValueError, match=r"grading = 0: must be > 0"):
        blade_mesh(bo105, 9, grading=0)
    with pytest.raises(ValueError, match=r"station r = 0.3 is not a free node"):
        blade_mesh(bo105, 5).node_dof(0.3, "w")
