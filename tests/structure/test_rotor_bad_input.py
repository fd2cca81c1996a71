"""Each kind of bad rotor input raises RotorConfigError naming the key, the value and the rule."""

import copy
import re

import pytest

from aeroelastic import RotorConfigError, load_rotor, rotor_from_dict
from aeroelastic.aero.free_wake import FreeWake
from aeroelastic.aero.inflow import inflow_model
from aeroelastic.structure.rotor import DATA_DIR
from wake.errors import WakeInputError
from wake.settings import WakeSettings

BASE = load_rotor("bo105").to_dict()


def changed(section, key, value):
    data = copy.deepcopy(BASE)
    if value is _DELETE:
        del data[section][key]
    else:
        data[section][key] = value
    return data


_DELETE = object()


@pytest.mark.parametrize(
    ("section", "key", "value", "message"),
    [
        # unknown key (a typo)
        ("blade", "chord", 0.08, r"\[blade\] unknown key\(s\) \['chord'\]; allowed keys"),
        # missing key
        (
            "blade",
            "mass_per_length_slug_ft",
            _DELETE,
            r"\[blade\] missing key 'mass_per_length_slug_ft'",
        ),
        # wrong types
        (
            "main_rotor",
            "radius_ft",
            "16.2",
            r"\[main_rotor\] radius_ft = '16.2': expected a number",
        ),
        ("main_rotor", "n_blades", 4.0, r"\[main_rotor\] n_blades = 4.0: expected an integer"),
        ("blade", "chord_nd", True, r"\[blade\] chord_nd = true: expected a number"),  # as TOML
        ("blade", "chord_nd", [0.08], r"expected a number"),
        # non-physical values
        (
            "main_rotor",
            "radius_ft",
            0.0,
            r"radius_ft = 0.0 ft: outside the allowed range \[0.1, 200\] \(a model rotor to 3 x",
        ),
        ("main_rotor", "radius_ft", -16.2, r"radius_ft = -16.2 ft: outside the allowed range"),
        ("blade", "chord_nd", -0.08, r"chord_nd = -0.08 R: outside the allowed range \(0, 0.5\]"),
        # a dimensionless key's message has no unit after the value
        ("main_rotor", "n_blades", 1, r"\] n_blades = 1: outside the allowed range \[2, 12\]$"),
        (
            "main_rotor",
            "n_blades",
            2**63 - 1,
            r"\] n_blades = 9223372036854775807: outside the allowed range \[2, 12\]$",
        ),
        ("main_rotor", "n_blades", "4", r"n_blades = '4': expected a number \(int\)$"),
        (
            "main_rotor",
            "n_blades",
            _DELETE,
            r"missing key 'n_blades' \(number of blades, dimensionless\)",
        ),
        ("main_rotor", "precone_deg", 12.0, r"precone_deg = 12.0 deg: outside .* \[-5, 10\]"),
        ("main_rotor", "precone_deg", -6.0, r"precone_deg = -6.0 deg: outside .* \[-5, 10\]"),
        ("blade", "flap_stiffness_nd", 0.0, r"flap_stiffness_nd = 0.0"),
        ("environment", "air_density_slug_ft3", -0.002, r"air_density_slug_ft3 = -0.002"),
        ("main_rotor", "omega_rad_s", float("nan"), r"omega_rad_s = nan: expected a finite number"),
        ("devices", "flap_stiffness_over_EI_R3", -1.0, r"flap_stiffness_over_EI_R3 = -1.0"),
        # a device outside the span
        ("devices", "location_nd", 1.2, r"location_nd = 1.2 R: outside the allowed range"),
        (
            "devices",
            "location_nd",
            0.03,
            r"\[devices\] location_nd = 0.03: must be a station in \(e, 1\]",
        ),
        # a flexure longer than the blade
        ("flexure", "outer_radius_nd", 1.5, r"outer_radius_nd = 1.5 R: outside the allowed range"),
        (
            "flexure",
            "outer_radius_nd",
            0.02,
            r"\[flexure\] outer_radius_nd = 0.02: must be a station",
        ),
        # inconsistent orderings
        ("blade", "root_cutout_nd", 0.01, r"root_cutout_nd = 0.01: must be in \[e, 1\)"),
        ("blade", "flatwise_radius_of_gyration_nd", 0.03, r"must not exceed polar_radius"),
        # stated groups inconsistent with the others beyond their tolerance
        (
            "main_rotor",
            "lock_number",
            7.0,
            r"lock_number = 7.0: inconsistent with rho a c R\^4 / I_b = 6.355",
        ),
        (
            "main_rotor",
            "solidity",
            0.12,
            r"solidity = 0.12: inconsistent with N_b c / \(pi R\) = 0.1019",
        ),
    ],
)
def test_bad_value(section, key, value, message):
    with pytest.raises(RotorConfigError, match=message):
        rotor_from_dict(changed(section, key, value))


def test_missing_and_unknown_tables():
    data = copy.deepcopy(BASE)
    del data["fuselage"]
    with pytest.raises(RotorConfigError, match=r"missing table \[fuselage\]"):
        rotor_from_dict(data)
    data = copy.deepcopy(BASE)
    data["tailrotor"] = {}
    with pytest.raises(RotorConfigError, match=r"unknown top-level key\(s\) \['tailrotor'\]"):
        rotor_from_dict(data)
    data = copy.deepcopy(BASE)
    data["blade"] = 3
    with pytest.raises(RotorConfigError, match=r"\[blade\] must be a table"):
        rotor_from_dict(data)
    data = copy.deepcopy(BASE)
    data["wake"] = "free"
    with pytest.raises(RotorConfigError, match=r"\[wake\] must be a table"):
        rotor_from_dict(data)
    data = copy.deepcopy(BASE)
    data["name"] = 5
    with pytest.raises(RotorConfigError, match=r"'name' = 5: expected a string"):
        rotor_from_dict(data)


def test_bad_files(tmp_path):
    with pytest.raises(
        RotorConfigError, match=r"rotor 'bo106': no such file.*packaged: \['bo105'\]"
    ):
        load_rotor("bo106")
    with pytest.raises(RotorConfigError, match="no such file"):
        load_rotor(tmp_path / "absent.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text(
        (DATA_DIR / "bo105.toml").read_text().replace("n_blades = 4", "n_blades = ", 1)
    )
    with pytest.raises(RotorConfigError, match=r"broken.toml: invalid TOML"):
        load_rotor(broken)


def bo105_text():
    """The packaged rotor file without its [wake] table (the last table)."""
    return (DATA_DIR / "bo105.toml").read_text(encoding="utf-8").split("\n[wake]")[0]


def with_blades(n_blades, wake=None):
    """BO-105 data with another blade count (the stated solidity and Lock number dropped)."""
    data = copy.deepcopy(BASE)
    data["main_rotor"]["n_blades"] = n_blades
    del data["main_rotor"]["solidity"], data["main_rotor"]["lock_number"]
    if wake is None:
        del data["wake"]
    else:
        data["wake"] = wake
    return data


def test_a_wake_step_that_puts_blades_off_the_grid_is_refused_at_load(tmp_path):
    # 24 deg divides 360 and lies in [0.5, 30], but its 15 steps do not hold 4 blades: the
    # wake's lattice refused it only once a free-wake run had started (a traceback); the load
    # refuses it, whatever inflow the run would use
    path = tmp_path / "rotor.toml"
    path.write_text(bo105_text() + "\n[wake]\ndpsi_deg = 24\n", encoding="utf-8")
    message = (
        r"^\[wake\] dpsi_deg = 24: 360/dpsi_deg = 15 azimuth steps, not a multiple of the 4 "
        r"blades; allowed: 360/\(4 k\) for a whole k, in \[0.5, 30\] \(nearest: 30 and 22.5\)$"
    )
    with pytest.raises(RotorConfigError, match=message):
        load_rotor(path)
    # the steps the message offers load, for other blade counts too (5 and 7 blades: 36 steps of
    # the 10 deg step are a multiple of neither)
    for n_blades, dpsi in ((4, 24.0), (5, 10.0), (7, 10.0)):
        with pytest.raises(RotorConfigError, match="azimuth steps") as error:
            rotor_from_dict(with_blades(n_blades, {"dpsi_deg": dpsi}))
        nearest = re.search(r"nearest: (.*)\)$", str(error.value)).group(1).split(" and ")
        assert len(nearest) == 2
        for step in map(float, nearest):
            rotor_from_dict(with_blades(n_blades, {"dpsi_deg": step}))
            assert WakeSettings(dpsi_deg=step).n_psi % n_blades == 0


def test_the_default_wake_step_is_checked_against_the_blades_before_a_free_wake_run():
    # no [wake] table: the rotor loads (a Drees run needs no wake), and the free wake refuses the
    # default 5 deg (72 steps) for 5 blades before computing anything
    rotor = rotor_from_dict(with_blades(5))
    message = r"^\[wake\] \(dpsi_deg not set: the WakeSettings default\) dpsi_deg = 5: 360/dpsi"
    with pytest.raises(RotorConfigError, match=message):
        inflow_model("free-wake", rotor)
    # settings given in Python are checked against the rotor as well
    with pytest.raises(WakeInputError, match="not a multiple of the 4 blades"):
        FreeWake(WakeSettings(dpsi_deg=24.0)).for_rotor(load_rotor("bo105"))
    assert inflow_model(FreeWake(WakeSettings(dpsi_deg=9.0)), rotor).settings.n_psi == 40


def test_an_unknown_wake_key_is_named_as_in_the_other_tables():
    with pytest.raises(
        RotorConfigError,
        match=r"^\[wake\] unknown key\(s\) \['bogus_key'\]; allowed keys: \['average_tolerance', ",
    ):
        load_rotor("bo105").with_changes(wake={"bogus_key": 1})


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("shed_wake", '"yes"', r"^\[wake\] shed_wake = 'yes': expected true or false$"),
        ("root_vortex", "1", r"^\[wake\] root_vortex = 1: expected true or false$"),
        (
            "progress",
            '"yes"',
            r"^\[wake\] progress = 'yes': expected true or false, or omit the key \(a progress",
        ),
    ],
)
def test_a_wake_switch_is_asked_for_in_toml_spelling(tmp_path, key, value, message):
    path = tmp_path / "rotor.toml"
    path.write_text(bo105_text() + f"\n[wake]\n{key} = {value}\n", encoding="utf-8")
    with pytest.raises(RotorConfigError, match=message):
        load_rotor(path)
    path.write_text(bo105_text() + f"\n[wake]\n{key} = false\n", encoding="utf-8")
    assert load_rotor(path).extra_sections["wake"][key] is False


@pytest.mark.parametrize(
    ("key", "message"),
    [
        ("release_height", "expected a number"),
        ("max_iterations", "expected a number"),
        ("core", "expected a string"),
    ],
)
def test_a_boolean_for_another_wake_key_is_written_as_in_the_file(tmp_path, key, message):
    path = tmp_path / "rotor.toml"
    path.write_text(bo105_text() + f"\n[wake]\n{key} = true\n", encoding="utf-8")
    with pytest.raises(RotorConfigError, match=rf"^\[wake\] {key} = true: {message}$"):
        load_rotor(path)


def test_scaling_names_the_factor_the_user_gave():
    rotor = load_rotor("bo105")  # flexure ratios 0.7, torsion device 0.116
    message = (
        r"^scaled_flexure: flap = -1 makes \[flexure\] flap_stiffness_ratio = 0.7 x -1 = -0.7, "
        r"outside its allowed range \(0, 10\]; allowed flap: \(0, 14.2857\]$"
    )
    with pytest.raises(RotorConfigError, match=message):
        rotor.scaled_flexure(flap=-1)
    # the factor range stated is the real one: 10/0.7 = 14.2857
    assert rotor.scaled_flexure(lag=14.285).flexure.lag_stiffness_ratio == pytest.approx(9.9995)
    with pytest.raises(RotorConfigError, match=r"^scaled_flexure: lag = 14.286 makes"):
        rotor.scaled_flexure(lag=14.286)
    with pytest.raises(RotorConfigError, match=r"^scaled_devices: torsion = -2 makes \[devices\]"):
        rotor.scaled_devices(torsion=-2.0)
    with pytest.raises(
        RotorConfigError, match=r"^scaled_flexure: torsion = 'x': expected a number"
    ):
        rotor.scaled_flexure(torsion="x")


def test_an_empty_rotor_file_names_the_missing_key(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("", encoding="utf-8")
    with pytest.raises(RotorConfigError, match=r"empty.toml: missing top-level key 'name' \("):
        load_rotor(path)


def test_a_rotor_file_with_a_byte_order_mark_loads(tmp_path):
    # Windows editors save UTF-8 with a BOM (EF BB BF), which tomllib reads as a bad statement
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + (DATA_DIR / "bo105.toml").read_bytes())
    assert load_rotor(path) == load_rotor("bo105")


@pytest.mark.parametrize("signature", [b"CDF\x01", b"CDF\x02", b"CDF\x05"])
def test_a_netcdf3_file_as_a_rotor_file_is_named(tmp_path, signature):
    # it was reported as invalid TOML at line 1, which sends a user to look for a typo
    path = tmp_path / "result.nc"
    path.write_bytes(signature + b"\x00\x00\x00\x00garbage")
    with pytest.raises(RotorConfigError, match="a netCDF-3 file"):
        load_rotor(path)
