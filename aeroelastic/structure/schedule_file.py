"""Device stiffness schedules (the paper's Eq. 5) read from and written to TOML files.

Format, one table per device, one key per harmonic, amplitudes in % of K̄ and phases in degrees
of ΔKⁿ sin(nψ + φₙ), or the cos/sin parts in % of K̄::

    [flap]
    2 = { amplitude_pct = 18.4, phase_deg = 44.4 }
    3 = { amplitude_pct = 47.1, phase_deg = 140.8 }

    [lag]
    2 = { cos_pct = 20.3, sin_pct = 30.7 }
"""

from __future__ import annotations

import math

import numpy as np

from aeroelastic.errors import ScheduleFileError
from aeroelastic.structure.devices import DEVICES, StiffnessSchedule
from aeroelastic.structure.toml_file import read_toml

_FORMS = ({"amplitude_pct", "phase_deg"}, {"cos_pct", "sin_pct"})


#: Largest amplitude or part of one harmonic, % of K̄: ten times the baseline stiffness.
MAX_PERCENT = 1000.0

#: Azimuths at which a schedule's K(ψ) ≥ 0 is checked (0.1° apart: far finer than the 20/rev
#: of the highest harmonic a file may hold).
CHECK_SAMPLES = 3600


def _number(where, key, value, limit=MAX_PERCENT):
    ok = not isinstance(value, bool) and isinstance(value, (int, float))
    if not ok or not math.isfinite(value) or abs(value) > limit:
        raise ScheduleFileError(
            f"{where}.{key} = {value!r}: must be a finite number within +-{limit:g}"
        )
    return float(value)


def check_positive(schedule, source):
    """Raise ScheduleFileError unless every device keeps K(ψ) ≥ 0 over the revolution.

    A device is a spring: a stiffness below zero is no device at all (the paper's unbounded
    optima can ask for one; ``rotorvib optimize`` bounds K(ψ) by default).
    """
    psi = 2.0 * math.pi * np.arange(CHECK_SAMPLES) / CHECK_SAMPLES
    ratio = schedule.stiffness_ratio(psi)
    for d, device in enumerate(DEVICES):
        k = int(np.argmin(ratio[d]))
        if ratio[d, k] < 0.0:
            raise ScheduleFileError(
                f"{source}: [{device}] makes K(psi) = {100 * ratio[d, k]:.1f} % of Kbar at psi = "
                f"{np.degrees(psi[k]):.1f} deg: a device stiffness cannot be negative"
            )


def schedule_from_dict(data, source="<dict>"):
    """Build a :class:`StiffnessSchedule` from the file's dictionary form.

    Raises
    ------
    ScheduleFileError
        Naming the device, harmonic and key at fault.
    """
    parts = {}
    for device, harmonics in data.items():
        if device not in DEVICES:
            raise ScheduleFileError(f"{source}: device {device!r} unknown; allowed {DEVICES}")
        if not isinstance(harmonics, dict):
            raise ScheduleFileError(f"{source}: [{device}] must be a table of harmonics")
        for key, entry in harmonics.items():
            where = f"{source}: {device}.{key}"
            if not key.isdigit() or not 1 <= int(key) <= 20:
                raise ScheduleFileError(f"{where}: harmonic must be an integer in [1, 20]")
            if not isinstance(entry, dict) or set(entry) not in _FORMS:
                raise ScheduleFileError(
                    f"{where} = {entry!r}: give amplitude_pct and phase_deg, or cos_pct and sin_pct"
                )
            if "amplitude_pct" in entry:
                amplitude = _number(where, "amplitude_pct", entry["amplitude_pct"]) / 100.0
                phase = math.radians(_number(where, "phase_deg", entry["phase_deg"], 1.0e4))
                value = (amplitude * math.sin(phase), amplitude * math.cos(phase))
            else:
                value = tuple(_number(where, k, entry[k]) / 100.0 for k in ("cos_pct", "sin_pct"))
            parts.setdefault(device, {})[int(key)] = value
    schedule = StiffnessSchedule.from_parts(parts)
    check_positive(schedule, source)
    return schedule


def read_schedule(path):
    """Read a schedule file (format in this module's docstring).

    Raises
    ------
    ScheduleFileError
        Besides what :func:`~aeroelastic.structure.toml_file.read_toml` refuses (a netCDF-3
        file among them): a file with no table at all, empty or only comments (it would read
        as no variation, the baseline, without a word).
    """
    data = read_toml(path, ScheduleFileError, "schedule file")
    if not data:
        raise ScheduleFileError(
            f"{path}: no table (an empty file, or comments only); a schedule file has a "
            "[device] table of harmonics, e.g. [flap] 2 = { amplitude_pct = 18.4, "
            "phase_deg = 44.4 }"
        )
    return schedule_from_dict(data, source=str(path))


def schedule_to_toml(schedule):
    """The schedule as file text: cos/sin parts in % of K̄ at full precision (a file read back
    gives the same schedule to round-off), amplitude and phase as a comment on each line."""
    amplitude, phase = schedule.amplitude_phase(degrees=True)
    lines = [
        "# Device stiffness schedule: K(psi) = Kbar [1 + sum_n (c_n cos n psi + s_n sin n psi)]",
        "# = Kbar [1 + sum_n A_n sin(n psi + phase_n)]; cos_pct, sin_pct: c_n, s_n in % of Kbar",
    ]
    for d, device in enumerate(DEVICES):
        rows = [
            f"{n} = {{ cos_pct = {float(100 * c)!r}, sin_pct = {float(100 * s)!r} }}"
            f"  # A = {100 * a:.4g} %, phase = {p:.4g} deg"
            for n, (c, s), a, p in zip(
                schedule.harmonics, schedule.coefficients[d], amplitude[d], phase[d], strict=True
            )
            if a > 0.0
        ]
        if rows:
            lines += ["", f"[{device}]", *rows]
    return "\n".join(lines) + "\n"
