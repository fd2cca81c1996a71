"""Any blade count: the azimuth grid follows N_b, and the hub passes only the N_b/rev family."""

import math

import numpy as np
import pytest

from aeroelastic.app.studies.cases import QUICK_SETTINGS
from aeroelastic.flight import FlightCondition, SolverSettings
from aeroelastic.results.solution import stacked_loads
from aeroelastic.structure.rotor import load_rotor
from aeroelastic.trim.solve import solve

BO105 = load_rotor("bo105")


def with_blades(n_blades):
    """The BO-105 with another blade count and the same blade (solidity N_b c / π R), and a
    free-wake step that puts every blade on its grid (the load checks it): 5° or the next
    finer (4.8° for 5 blades)."""
    main = {**BO105.to_dict()["main_rotor"], "n_blades": n_blades}
    main["solidity"] = BO105.main_rotor.solidity * n_blades / BO105.main_rotor.n_blades
    dpsi = 360.0 / (n_blades * math.ceil(72 / n_blades))
    return BO105.with_changes(main_rotor=main, wake={"dpsi_deg": dpsi})


@pytest.mark.parametrize("n_blades", [3, 5])
def test_rotors_of_three_and_five_blades_solve(n_blades):
    ds = solve(with_blades(n_blades), FlightCondition(0.3), "drees", settings=QUICK_SETTINGS)
    assert ds.attrs["n_blades"] == n_blades and ds.attrs["settings_n_psi"] == 18 * n_blades
    # identical blades: the hub sum cancels every harmonic but the multiples of N_b (and the
    # steady loads), to round-off of the loads (1e-9 of the thrust)
    loads = stacked_loads(ds)
    amplitude = np.hypot(loads.sel(part="cos"), loads.sel(part="sin"))
    passed = amplitude.harmonic % n_blades == 0
    assert float(amplitude.where(~passed).max()) < 1e-9 * float(ds.Fz0)
    assert float(amplitude.sel(harmonic=n_blades).max()) > 1e-3 * float(ds.Fz0)


def test_an_azimuth_grid_that_misses_a_blade_is_refused():
    with pytest.raises(ValueError, match="n_psi = 72: must be a multiple of the blade count 5"):
        solve(with_blades(5), FlightCondition(0.3), "drees", settings=SolverSettings(n_psi=72))
