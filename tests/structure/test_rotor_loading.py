"""The BO-105 rotor file, the derived groups and the variant calls."""

import dataclasses
import math
import pickle
from pathlib import Path

import pytest

import aeroelastic
from aeroelastic.aero.free_wake import wake_settings_from_rotor
from aeroelastic.structure.rotor import DATA_DIR, SECTIONS, Rotor, load_rotor, rotor_from_dict

BO105 = load_rotor("bo105")


def test_packaged_rotor_is_table1():
    t1 = {  # the paper's Table 1 (also aeroelastic/data/reference/paper_tables.toml)
        ("main_rotor", "n_blades"): 4,
        ("main_rotor", "omega_rad_s"): 40.1234,
        ("main_rotor", "ct_over_sigma"): 0.07,
        ("main_rotor", "lock_number"): 6.34,
        ("main_rotor", "solidity"): 0.1,
        ("main_rotor", "radius_ft"): 16.2,
        ("blade", "chord_nd"): 0.08,
        ("blade", "mass_per_length_slug_ft"): 0.135,
        ("blade", "flap_stiffness_nd"): 0.008345,
        ("blade", "lag_stiffness_nd"): 0.023198,
        ("blade", "torsion_stiffness_nd"): 0.003822,
        ("blade", "lift_curve_slope_per_rad"): 5.73,
        ("blade", "drag_coefficient_cd0"): 0.0095,
        ("blade", "drag_coefficient_cd2_per_rad2"): 0.2,
        ("blade", "pitching_moment_coefficient"): 0.0,
        ("flexure", "outer_radius_nd"): 0.2,
        ("flexure", "flap_stiffness_ratio"): 0.7,
        ("flexure", "lag_stiffness_ratio"): 0.7,
        ("flexure", "torsion_stiffness_ratio"): 0.7,
        ("devices", "flap_attachment_angle_deg"): 15.0,
        ("devices", "lag_attachment_angle_deg"): 15.0,
        ("devices", "flap_attachment_offset_chords"): 0.5,
        ("devices", "lag_attachment_offset_chords"): 0.5,
        ("tail_rotor", "n_blades"): 4,
        ("tail_rotor", "radius_ft"): 3.24,
        ("tail_rotor", "solidity"): 0.15,
        ("tail_rotor", "omega_ratio"): 5.0,
        ("tail_rotor", "lift_curve_slope_per_rad"): 6.0,
        ("tail_rotor", "x_nd"): 1.2,
        ("tail_rotor", "z_nd"): 0.2,
        ("horizontal_tail", "area_over_disk"): 0.011,
        ("horizontal_tail", "lift_curve_slope_per_rad"): 6.0,
        ("horizontal_tail", "x_nd"): 0.95,
        ("fuselage", "cg_x_nd"): 0.0,
        ("fuselage", "cg_y_nd"): 0.0,
        ("fuselage", "hub_height_nd"): 0.2,
        ("fuselage", "weight_lb"): 5800.0,
        # docs/model.md §1–§2
        ("main_rotor", "hub_offset_nd"): 0.04,
        ("blade", "polar_radius_of_gyration_nd"): 0.02125,
        ("blade", "flatwise_radius_of_gyration_nd"): 0.0,
        ("devices", "location_nd"): 0.2,
        ("devices", "flap_stiffness_over_EI_R3"): 520.0,
        ("devices", "lag_stiffness_over_EI_R3"): 510.0,
        ("devices", "torsion_stiffness_over_GJ_R"): 0.116,
    }
    for (section, key), value in t1.items():
        assert getattr(getattr(BO105, section), key) == value, (section, key)
    assert isinstance(BO105.main_rotor.n_blades, int)


def test_device_values_are_the_per_ft_reading_of_table1():
    # docs/model.md §2: the printed K/EI behave as 1/ft^3 (1/ft for torsion); 0.1 % is the
    # rounding of the printed five-digit values
    R = BO105.radius_ft
    assert math.isclose(BO105.devices.flap_stiffness_over_EI_R3, 0.12231 * R**3, rel_tol=1e-3)
    assert math.isclose(BO105.devices.lag_stiffness_over_EI_R3, 0.11996 * R**3, rel_tol=1e-3)
    assert math.isclose(BO105.devices.torsion_stiffness_over_GJ_R, 0.00716 * R, rel_tol=1e-3)


def test_derived_groups():
    # docs/model.md §3: Lock number from m0, c, a, R and sea-level density; 0.5 % covers the
    # three-digit printing of 6.34 and the 0.002377 density
    assert math.isclose(BO105.lock_number, 6.34, rel_tol=5e-3)
    assert math.isclose(BO105.solidity, 4 * 0.08 / math.pi, rel_tol=1e-12)  # definition
    # Ω R = 650 ft/s (docs/model.md §3), to the digits of Table 1
    assert math.isclose(BO105.omega_rad_s * BO105.radius_ft, 650.0, rel_tol=1e-4)
    # thrust at C_T/σ = 0.07, σ = 0.1: 5796 lb (docs/model.md §3), 0.1 % for its printed digits
    mr = BO105.main_rotor
    area = math.pi * BO105.radius_ft**2
    thrust = (
        BO105.environment.air_density_slug_ft3 * area * 650.0**2 * mr.solidity * mr.ct_over_sigma
    )
    assert math.isclose(thrust, 5796.0, rel_tol=1e-3)
    # scales: m0 Ω² R² and m0 Ω² R³ (definition)
    assert math.isclose(BO105.force_scale_lb, 0.135 * 40.1234**2 * 16.2**2, rel_tol=1e-14)
    assert math.isclose(BO105.moment_scale_ft_lb, BO105.force_scale_lb * 16.2, rel_tol=1e-14)


def test_section_properties_softened_flexure():
    p = BO105.section_properties([0.1, 0.19, 0.21, 0.9])
    b = BO105.blade
    assert list(p.flap_stiffness) == [0.7 * b.flap_stiffness_nd] * 2 + [b.flap_stiffness_nd] * 2
    assert list(p.torsion_stiffness[[0, 3]]) == [
        0.7 * b.torsion_stiffness_nd,
        b.torsion_stiffness_nd,
    ]
    assert all(p.structural_twist == 0.0)  # Table 1 matches zero structural pretwist


def test_round_trip_and_frozen():
    assert rotor_from_dict(BO105.to_dict()) == BO105
    with pytest.raises(AttributeError):
        BO105.blade.chord_nd = 0.1


def test_variants_are_validated_copies():
    stiff = BO105.scaled_flexure(flap=1.25)
    # Sec. IV.C.5: the flexure flap stiffness +25 %
    assert stiff.flexure.flap_stiffness_ratio == pytest.approx(0.875, rel=1e-15)
    assert stiff.flexure.lag_stiffness_ratio == 0.7 and BO105.flexure.flap_stiffness_ratio == 0.7
    double = BO105.scaled_devices(torsion=2.0)
    # Table 5c: twice the torsion device
    assert double.device_stiffness_nd["torsion"] == pytest.approx(
        2 * BO105.device_stiffness_nd["torsion"], rel=1e-15
    )
    assert (
        BO105.with_changes(blade={"structural_pretwist_deg": -8.0}).blade.structural_pretwist_deg
        == -8.0
    )
    with pytest.raises(aeroelastic.RotorConfigError, match="flap_stiffness_ratio"):
        BO105.scaled_flexure(flap=-1.0)
    with pytest.raises(aeroelastic.RotorConfigError, match="unknown section"):
        BO105.with_changes(rotor={"x": 1})
    uniform = BO105.uniform_blade()
    assert uniform.flexure.flap_stiffness_ratio == 1.0
    assert all(v == 0.0 for v in uniform.device_stiffness_nd.values())


def test_the_documented_physical_core_loads_from_a_rotor_file(tmp_path):
    # the [wake] keys of docs/rotor_file.md's physical core, read from the document itself so
    # that it cannot drift from the code; a value out of range is refused naming its key
    doc = (Path(__file__).parents[2] / "docs" / "rotor_file.md").read_text()
    block = doc.split("### A physical tip-vortex core")[1].split("```toml\n")[1].split("```")[0]
    lines = (DATA_DIR / "bo105.toml").read_text().splitlines(keepends=True)
    text = "".join(line for line in lines if not line.startswith("core_radius0"))  # [wake] last
    path = tmp_path / "physical_core.toml"
    path.write_text(text + block)
    settings = wake_settings_from_rotor(load_rotor(path))
    assert (settings.core_radius0, settings.sheet_core, settings.station_core_radius) == (
        0.008,
        0.05,
        0.04,
    )
    path.write_text(text + "station_core_radius = 0.5\n")
    with pytest.raises(aeroelastic.RotorConfigError, match=r"\[wake\].*station_core_radius"):
        load_rotor(path)


def test_the_wake_table_passes_through_validated_and_other_tables_are_refused(tmp_path):
    text = (DATA_DIR / "bo105.toml").read_text().split("\n[wake]")[0]  # bo105 has its own
    path = tmp_path / "with_wake.toml"
    path.write_text(text + "\n[wake]\ndpsi_deg = 10.0\nn_free_turns = 3\n")
    rotor = load_rotor(path)
    assert rotor.extra_sections["wake"] == {"dpsi_deg": 10.0, "n_free_turns": 3}
    assert rotor.to_dict()["wake"]["n_free_turns"] == 3
    assert (
        rotor.with_changes(flexure={"flap_stiffness_ratio": 0.8}).extra_sections["wake"][
            "n_free_turns"
        ]
        == 3
    )
    # validated at load, for every run: a Drees run of a rotor with a bad [wake] fails too
    path.write_text(text + "\n[wake]\nn_turns = 4\n")
    with pytest.raises(aeroelastic.RotorConfigError, match=r"\[wake\].*n_turns"):
        load_rotor(path)
    path.write_text(text + "\n[wake]\ndpsi_deg = 7.0\n")
    with pytest.raises(aeroelastic.RotorConfigError, match=r"\[wake\].*dpsi_deg"):
        load_rotor(path)
    path.write_text(text + "\n[solver]\ntolerance = 1e-6\n")  # read by nothing: refused
    with pytest.raises(aeroelastic.RotorConfigError, match="unknown top-level key"):
        load_rotor(path)


def test_every_key_is_documented():
    # docs/rotor_file.md lists every key of every table
    doc = (DATA_DIR.parents[1] / "docs" / "rotor_file.md").read_text()
    for section, cls in SECTIONS.items():
        assert f"[{section}]" in doc, section
        for f in dataclasses.fields(cls):
            assert f"`{f.name}`" in doc, (section, f.name)
    assert isinstance(BO105, Rotor)


def test_rotor_pickles_with_its_pass_through_tables():
    # A rotor crosses process and dask boundaries as itself (validated again on the way in).
    rotor = load_rotor("bo105").scaled_flexure(flap=0.75)
    again = pickle.loads(pickle.dumps(rotor))
    assert again == rotor and again.to_dict() == rotor.to_dict()
    assert dict(again.extra_sections["wake"]) == dict(rotor.extra_sections["wake"])
