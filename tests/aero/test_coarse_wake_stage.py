"""The grid sequencing's coarse wake step puts every blade on its azimuth grid, for any blade
count (the default 10° has 36 steps: no multiple of 5, 7, 8, 10 or 11 blades)."""

import math

import pytest

from aeroelastic.aero.free_wake_coupling import CouplingSettings, wake_stages
from wake.errors import WakeInputError
from wake.lattice import WakeLattice
from wake.settings import WakeSettings


@pytest.mark.parametrize("n_blades", range(2, 13))
def test_the_coarse_stage_is_the_largest_step_the_blades_fit(n_blades):
    fine = WakeSettings(dpsi_deg=360.0 / (n_blades * math.ceil(60 / n_blades)))  # ≤ 6°
    coarse, last = wake_stages(fine, CouplingSettings(), n_blades)
    assert last is fine
    # the wake's own lattice takes it (with 36 steps it refuses 5 blades: test_wake_lattice)
    WakeLattice.from_settings(coarse, n_blades, 0.1)
    # at most the coupling's 10°, and the largest such: one blade's worth of steps fewer is over
    assert coarse.dpsi_deg <= 10.0 and 360.0 / (coarse.n_psi - n_blades) > 10.0
    if 36 % n_blades == 0:  # the default step, unchanged where the blades fit it (the BO-105)
        assert coarse.dpsi_deg == 10.0
    assert coarse.n_psi == {5: 40, 7: 42, 8: 40, 10: 40, 11: 44}.get(n_blades, 36)


def test_no_coarse_stage_when_off_or_not_coarser():
    fine = WakeSettings(dpsi_deg=10.0)
    assert wake_stages(fine, CouplingSettings(coarse_dpsi_deg=0.0), 4) == [fine]
    assert wake_stages(fine, CouplingSettings(), 4) == [fine]  # 10° is not coarser than 10°
    assert [s.dpsi_deg for s in wake_stages(fine, CouplingSettings(coarse_dpsi_deg=15.0), 4)] == [
        15.0,
        10.0,
    ]
    # a coarse step below the wake's own range, finer than the fine wake, is no stage (it raised
    # from the blade-step search before)
    fine = WakeSettings(dpsi_deg=4.8)
    assert wake_stages(fine, CouplingSettings(coarse_dpsi_deg=0.3), 5) == [fine]


def test_a_suggested_step_copied_from_the_message_is_accepted():
    # every step count the wake allows: the message's digits must give 360/dpsi whole again
    for n_psi in range(12, 721):
        WakeSettings(dpsi_deg=float(f"{360.0 / n_psi:.15g}"))
    with pytest.raises(WakeInputError, match=r"nearest: 1\.26315789473684 and 1\.24137931034483"):
        WakeSettings(dpsi_deg=1.25).require_blades(5)
