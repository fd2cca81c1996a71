"""The ``rotorvib`` command line.

Each subcommand is one function decorated with :func:`command`: it receives its argparse
sub-parser, declares its options and returns the function that runs it (taking the parsed
arguments, returning the exit status). Adding ``solve``, ``optimize`` or ``reproduce`` is adding
one such function. Invalid input (an :class:`InputError`, e.g. a bad rotor file) is printed as
one line on stderr and exits with status 2, without a traceback; a solver that does not converge
(a :class:`ConvergenceError`: trim, response, wake relaxation, wake coupling, control) is one
line with its iterations and last residuals, exit status 3. Every output path is checked
before any computing by creating a file where the result will go; a write that still fails
after the computing (a disk filled meanwhile) is one line naming the path and the reason, exit
status 4.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
from pathlib import Path

from aeroelastic.errors import ConvergenceError, InputError

#: Registered subcommands: name -> (help text, configure function).
COMMANDS = {}

#: Exit status of invalid input.
EXIT_BAD_INPUT = 2

#: Exit status of a solver that did not converge (no result written).
EXIT_NOT_CONVERGED = 3

#: Exit status of a result computed but not written (its path passed the checks, then failed).
EXIT_WRITE_FAILED = 4


class OutputWriteError(Exception):
    """An output file could not be written after the computing."""


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows each option's default, except where it has none or its help already says it."""

    def _get_help_string(self, action):
        if action.default in (None, False) or "default" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def command(name, help):
    """Register ``configure(parser) -> run(args) -> int`` as the subcommand ``name``."""

    def register(configure):
        COMMANDS[name] = (help, configure)
        return configure

    return register


def _parsed(text, kind):
    """``kind(text)`` (int or float), or NaN where ``text`` is not one: every range test of the
    argparse types below then fails, and the type's own message names what it expects."""
    try:
        return kind(text)
    except ValueError:
        return math.nan


def _positive_int(text):
    """An argparse type: an integer >= 1."""
    value = _parsed(text, int)
    if not value >= 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected an integer >= 1")
    return value


def _integer_up_to(top, shown):
    """An argparse type: an integer in [0, top] (``shown``: how the message writes top)."""

    def integer(text):
        value = _parsed(text, int)
        if not 0 <= value <= top:
            raise argparse.ArgumentTypeError(f"{text!r}: expected an integer in [0, {shown}]")
        return value

    return integer


#: Most blade finite elements: the solver's own cap (SolverSettings.n_elements); 60 elements
#: (660 DOF) are far past Table 1's convergence (19 elements move no frequency by 1.2 %), and
#: thousands take minutes of eigen-solution.
MAX_ELEMENTS = 60


#: The range of ``--elements``, as its help and its errors state it: the least count is the
#: rotor's (one element per segment between the nodes its flexure end and device require).
ELEMENTS_RANGE = f"an integer from the rotor's least (2 for bo105) to {MAX_ELEMENTS}"


def _element_count(text):
    """An argparse type: an element count in [1, MAX_ELEMENTS]; the rotor's least count is
    checked by :func:`_check_elements` once the rotor is loaded."""
    value = _parsed(text, int)
    if not 1 <= value <= MAX_ELEMENTS:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected {ELEMENTS_RANGE} (19 already converge Table 1 to 1.2 %)"
        )
    return value


def _check_elements(parser, rotor, n_elements):
    """Before any computing: ``rotor``'s mesh can have ``n_elements`` (a node at each required
    station needs at least one element per segment between them)."""
    from aeroelastic.structure.mesh import blade_mesh

    try:
        blade_mesh(rotor, n_elements)
    except ValueError as exc:
        parser.error(f"--elements {n_elements}: {exc}; at most {MAX_ELEMENTS}")


#: ``--damping`` forms (one-line error otherwise).
DAMPING_FORMS = "none, modal:ZETA or rayleigh:ALPHA,BETA"


def _damping(text):
    """The structural damping of ``--damping``: none, modal:ZETA or rayleigh:ALPHA,BETA."""
    from aeroelastic.structure.damping import ModalDamping, NoDamping, RayleighDamping

    kind, _, values = text.partition(":")
    try:
        numbers = [float(v) for v in values.split(",")] if values else []
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected {DAMPING_FORMS}") from None
    try:
        if kind == "none" and not values:
            return NoDamping()
        if kind == "modal" and len(numbers) == 1:
            return ModalDamping(numbers[0])
        if kind == "rayleigh" and len(numbers) == 2:
            return RayleighDamping(*numbers)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}") from None
    raise argparse.ArgumentTypeError(f"{text!r}: expected {DAMPING_FORMS}")


def _add_model_arguments(parser):
    """The options beyond the paper's model (docs/model.md §12), each off by default."""
    from aeroelastic.aero.unsteady import AERODYNAMICS_MODELS, LeishmanBeddoes

    group = parser.add_argument_group("model options (default: the paper's model)")
    group.add_argument(
        "--aerodynamics",
        choices=list(AERODYNAMICS_MODELS),
        default="quasi-steady",
        help="section aerodynamics: quasi-steady (the paper's), leishman-beddoes "
        "(attached-flow indicial lag of the lift) or leishman-beddoes-stall (with its dynamic "
        "stall: trailing-edge separation and leading-edge vortex, NACA 0012 at M 0.3)",
    )
    group.add_argument(
        "--inflow-response",
        choices=list(LeishmanBeddoes.inflow_responses),
        default="wagner",
        help="with leishman-beddoes(-stall): the indicial function of the inflow's part of the "
        "angle of attack, wagner (like every other change) or kussner (a gust the section "
        "penetrates)",
    )
    group.add_argument(
        "--pitch-rate", action="store_true", help="lift at the three-quarter-chord angle"
    )
    group.add_argument(
        "--apparent-mass",
        action="store_true",
        help="non-circulatory lift and moment (pitch-rate damping)",
    )
    group.add_argument("--tip-loss", action="store_true", help="Prandtl tip loss on the lift")
    group.add_argument(
        "--compressibility",
        action="store_true",
        help="Prandtl-Glauert lift slope and drag rise (sea-level speed of sound, M_dd 0.75)",
    )
    group.add_argument(
        "--damping",
        type=_damping,
        default=None,
        help=f"structural damping: {DAMPING_FORMS} (default none: the paper gives no value)",
    )
    group.add_argument(
        "--radial-inertia", action="store_true", help="radial inertia -m u'' in the loads"
    )


def _model_options(args):
    """The ModelOptions of the parsed ``_add_model_arguments``."""
    from aeroelastic.aero.compressibility import Compressibility
    from aeroelastic.aero.dynamic_stall import DynamicStall
    from aeroelastic.aero.unsteady import STALL_NAME, LeishmanBeddoes
    from aeroelastic.response.options import ModelOptions
    from aeroelastic.structure.damping import NoDamping

    aerodynamics = args.aerodynamics
    if args.inflow_response != "wagner":
        if aerodynamics not in (LeishmanBeddoes.name, STALL_NAME):
            raise InputError(
                f"--inflow-response {args.inflow_response}: "
                f"needs --aerodynamics {LeishmanBeddoes.name} or {STALL_NAME}"
            )
        stall = DynamicStall() if aerodynamics == STALL_NAME else None
        aerodynamics = LeishmanBeddoes(inflow_response=args.inflow_response, dynamic_stall=stall)
    return ModelOptions(
        aerodynamics=aerodynamics,
        pitch_rate=args.pitch_rate,
        apparent_mass=args.apparent_mass,
        tip_loss=args.tip_loss,
        compressibility=Compressibility() if args.compressibility else None,
        damping=NoDamping() if args.damping is None else args.damping,
        radial_inertia=args.radial_inertia,
    )


def _distinct_names(option, text):
    """Comma-separated names, each once: ``--devices flap,flap`` is a mistake, not a choice."""
    names = [n.strip() for n in text.split(",")]
    if names == [""]:
        raise InputError(f"{option} {text!r}: an empty list; give comma-separated names")
    if "" in names:
        raise InputError(f"{option} {text!r}: an empty name (two commas, or one at an end)")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise InputError(f"{option} {text}: each name once (repeated: {repeated})")
    return names


def _add_output_arguments(parser, what):
    parser.add_argument("--out", help=f"write the {what} to this netCDF file")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing --out file")


def _probe_directory(directory):
    """Create and remove a temporary file in ``directory``, as the atomic writes do
    (:func:`aeroelastic.results.netcdf_io.atomic_path`): a directory that passes takes the
    result. ``os.access`` would not tell: root passes it for /proc or a read-only mount.

    Raises
    ------
    OSError
        If the file cannot be created there.
    """
    fd, name = tempfile.mkstemp(prefix=".rotorvib-probe-", dir=directory)
    os.close(fd)
    os.unlink(name)


def _figure_formats():
    """The file extensions Matplotlib can save a figure as here (png, pdf, svg, ...): pgf only
    where its TeX system is installed (Matplotlib lists it anyway, then fails on saving)."""
    import shutil

    from matplotlib import rcParams
    from matplotlib.figure import Figure

    formats = dict(Figure().canvas.get_supported_filetypes())
    if not shutil.which(rcParams["pgf.texsystem"]):
        formats.pop("pgf", None)
    return formats


def _check_output_file(parser, option, path, overwrite, figure=False):
    """Before any computing: ``path`` can be written as a file (its directory exists and takes
    a new file, it is not a directory; a ``figure`` has an extension Matplotlib saves) and,
    unless ``overwrite``, is not an existing file."""
    if path is None:
        return
    if not str(path).strip():
        parser.error(f"{option} {path!r}: an empty path; give a file name")
    target = Path(path)
    if target.is_dir():
        parser.error(f"{option} {path}: a directory; give a file name")
    # the directory the atomic write creates its temporary file in (a link is replaced itself)
    directory = target.absolute().parent
    if not directory.is_dir():
        parser.error(f"{option} {path}: the directory does not exist")
    if figure:
        formats = _figure_formats()
        if target.suffix.lower().lstrip(".") not in formats:
            parser.error(
                f"{option} {path}: the extension {target.suffix or '(none)'} is not a figure "
                f"format; allowed {', '.join(sorted(formats))}"
            )
    try:
        _probe_directory(directory)
    except OSError as exc:
        parser.error(f"{option} {path}: cannot write in {directory} ({exc.strerror or exc})")
    if target.exists() and not overwrite:
        parser.error(f"{option} {path}: the file exists; give --overwrite to replace it")


def _check_outputs(parser, overwrite, files, figures=()):
    """Before any computing: each output file of a command (``files``: (option, path) pairs,
    path None where not given; the options in ``figures`` are figures) is writable, and no two
    are the same file (the second would overwrite the first)."""
    seen = {}
    for option, path in files:
        _check_output_file(parser, option, path, overwrite, figure=option in figures)
        if path is None:
            continue
        resolved = Path(path).resolve()
        if resolved in seen:
            parser.error(f"{seen[resolved]} and {option} are the same file {path}: give two paths")
        seen[resolved] = option


def _check_output_dir(parser, option, path):
    """Before any computing: ``path`` is, or is made, a directory that takes a new file."""
    target = Path(path).resolve()
    if target.exists() and not target.is_dir():
        parser.error(f"{option} {path}: a file; give a directory")
    existing = next(p for p in (target, *target.parents) if p.exists())
    if not existing.is_dir():
        parser.error(f"{option} {path}: {existing} is a file, not a directory")
    try:
        target.mkdir(parents=True, exist_ok=True)
        _probe_directory(target)
    except OSError as exc:
        parser.error(f"{option} {path}: cannot write in {target} ({exc.strerror or exc})")


def _write(option, path, write, *args):
    """``write(*args, path)``, then "wrote PATH"; an OSError (after the computing: the path
    passed the checks) becomes an OutputWriteError naming the option, the path and the reason."""
    try:
        write(*args, path)
    except OSError as exc:
        raise OutputWriteError(
            f"{option} {path}: not written ({exc.strerror or exc}); the result is lost"
        ) from None
    print(f"wrote {path}")


def _add_rotor_argument(parser):
    parser.add_argument(
        "--rotor", default="bo105", help="packaged rotor name or path to a rotor TOML file"
    )


def _add_elements_argument(parser):
    parser.add_argument(
        "--elements",
        type=_element_count,
        default=5,
        help=f"blade finite elements: {ELEMENTS_RANGE}",
    )


@command("modes", help="rotating natural frequencies and mode shapes of the blade")
def modes_command(parser):
    _add_rotor_argument(parser)
    _add_elements_argument(parser)
    _add_output_arguments(parser, "modes dataset")

    def run(args):
        from aeroelastic.results.netcdf_io import write_dataset
        from aeroelastic.structure.modes import natural_modes
        from aeroelastic.structure.rotor import load_rotor

        _check_outputs(parser, args.overwrite, [("--out", args.out)])
        rotor = load_rotor(args.rotor)
        _check_elements(parser, rotor, args.elements)
        ds = natural_modes(rotor, n_elements=args.elements)
        print(_modes_table(ds, rotor))
        if args.out:
            _write("--out", args.out, write_dataset, ds)
        return 0

    return run


def _modes_table(ds, rotor):
    """Text table of the frequencies, with Table 1 and the % difference for the bo105 rotor."""
    from aeroelastic.app.paper import table1_frequencies

    table1 = table1_frequencies()
    compare = rotor.name == "bo105"
    head = f"{'mode':<11}{'1/rev':>9}{'Hz':>9}"
    head += f"{'Table 1':>10}{'diff %':>9}" if compare else ""
    lines = [f"{rotor.name}: {ds.attrs['n_elements']} elements", head]
    for label, f, hz in zip(
        ds.label.values, ds.frequency.values, ds.frequency_hz.values, strict=True
    ):
        line = f"{label:<11}{f:9.4f}{hz:9.3f}"
        if compare and label in table1:
            ref = table1[label]
            line += f"{ref:10.3f}{100 * (f / ref - 1):9.3f}"
        lines.append(line)
    return "\n".join(lines)


def _modes_counts(text):
    """Parse "flap=4,lag=4,torsion=2" into mode counts; a kind not listed keeps the paper's
    count (4 flap, 4 lag, 2 torsion). The counts are checked as every modal basis checks them
    (:func:`aeroelastic.structure.modes.check_mode_counts`); whether the mesh has that many
    modes, when it is built."""
    from aeroelastic.structure.modes import (
        PAPER_MODE_COUNTS,
        ModeSelectionError,
        check_mode_counts,
    )

    try:
        pairs = [(k.strip(), int(v)) for k, v in (item.split("=") for item in text.split(","))]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected kind=count pairs, e.g. flap=4,lag=4,torsion=2"
        ) from None
    if len({k for k, _ in pairs}) != len(pairs):
        raise argparse.ArgumentTypeError(f"{text!r}: each kind once")
    counts = {**PAPER_MODE_COUNTS, **dict(pairs)}
    try:
        check_mode_counts(counts)
    except ModeSelectionError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}") from None
    return counts


@command("solve", help="trimmed periodic aeroelastic solution and its N_b/rev hub loads")
def solve_command(parser):
    from aeroelastic.aero.inflow import INFLOW_MODELS

    _add_rotor_argument(parser)
    parser.add_argument("--mu", type=float, required=True, help="advance ratio, 0 to 0.5")
    parser.add_argument(
        "--inflow", choices=sorted(INFLOW_MODELS), default="drees", help="inflow model"
    )
    parser.add_argument(
        "--stiffness",
        help="device stiffness schedule: a schedule TOML file (docs/schedule_file.md) or the "
        "netCDF file of rotorvib optimize --out (its optimal schedule)",
    )
    parser.add_argument(
        "--modes",
        type=_modes_counts,
        default=None,
        help="modes per kind, e.g. flap=4,lag=4,torsion=2 (a kind not listed keeps the paper's "
        "count; default 4 flap, 4 lag, 2 torsion)",
    )
    _add_elements_argument(parser)
    _add_model_arguments(parser)
    _add_output_arguments(parser, "solution dataset")

    def run(args):
        from aeroelastic.flight import FlightCondition, SolverSettings
        from aeroelastic.results.netcdf_io import write_dataset
        from aeroelastic.structure.rotor import load_rotor
        from aeroelastic.trim.solve import solve

        _check_outputs(parser, args.overwrite, [("--out", args.out)])
        try:
            flight = FlightCondition(mu=args.mu)
            overrides = {} if args.modes is None else {"modes": tuple(args.modes.items())}
            settings = SolverSettings(n_elements=args.elements, **overrides)
        except ValueError as exc:
            parser.error(str(exc))
        rotor = load_rotor(args.rotor)
        _check_elements(parser, rotor, args.elements)
        schedule = _read_stiffness(args.stiffness) if args.stiffness else None
        ds = solve(
            rotor,
            flight,
            inflow=args.inflow,
            stiffness=schedule,
            settings=settings,
            progress=True,
            options=_model_options(args),
        )
        print(_solution_report(ds, args.stiffness))
        if args.out:
            _write("--out", args.out, write_dataset, ds)
        return 0

    return run


def _read_stiffness(path):
    """The schedule of ``--stiffness``: a schedule TOML file, or an optimal-control netCDF file."""
    from aeroelastic.control.dataset import optimal_schedule
    from aeroelastic.results.netcdf_io import is_netcdf4, read_dataset
    from aeroelastic.structure.schedule_file import read_schedule

    if not (Path(path).is_file() and is_netcdf4(path)):
        return read_schedule(path)  # a schedule file, or the one-line error of a bad path
    try:
        ds = read_dataset(path)
    except (ValueError, OSError) as exc:  # truncated or damaged (h5py's reason), unreadable
        reason = str(exc).removeprefix(f"{path}: ")  # read_dataset's messages name the path
        raise InputError(f"--stiffness {path}: {reason}") from None
    try:
        return optimal_schedule(ds)
    except InputError as exc:
        raise InputError(f"--stiffness {path}: {exc}") from None


def _schedule_line(ds, source):
    """The line naming the stiffness schedule a solution applied: its file and its harmonics."""
    import numpy as np

    amplitude, phase = ds.device_amplitude, ds.device_phase
    parts = [
        f"{d} {int(n)}/rev {float(amplitude.sel(device=d, device_harmonic=n)):.4g} % at "
        f"{float(phase.sel(device=d, device_harmonic=n)):.4g} deg"
        for d in ds.device.values
        for n in ds.device_harmonic.values
        if np.nan_to_num(float(amplitude.sel(device=d, device_harmonic=n))) > 0.0
    ]
    return f"stiffness schedule: {source} ({'; '.join(parts) or 'no variation: the baseline'})"


def _solution_report(ds, stiffness=None):
    """Text report of a solution: the schedule applied (``stiffness``: its file, None for the
    baseline), controls, and the N_b/rev hub loads beside the paper's."""
    from aeroelastic.app.paper import paper_hub_vibration

    newton = ds.sizes["trim_iteration"] - 1
    trimmed = f"trimmed in {newton} Newton iterations"
    if "coupling_iteration" in ds.sizes:  # each outer iteration re-trims from the last one
        trimmed = (
            f"trimmed with the free wake in {ds.sizes['coupling_iteration']} outer iterations "
            f"(the last re-trim took {newton} Newton iterations)"
        )
    lines = [
        f"{ds.attrs['rotor']}: mu = {ds.attrs['mu']}, {ds.attrs['inflow_model']} inflow, modes "
        f"{ds.attrs['settings_modes']}; {trimmed} "
        f"(residual {float(ds.trim_residual[-1]):.1e} of the weight)",
        *([_schedule_line(ds, stiffness)] if stiffness else []),
        *_options_line(ds),
        "",
        f"{'control':<10}{'deg':>9}",
    ]
    lines += [
        f"{c:<10}{v:9.3f}" for c, v in zip(ds.control.values, ds.controls.values, strict=True)
    ]
    paper = paper_hub_vibration(ds.attrs["mu"], ds.attrs["inflow_model"])
    nb = ds.attrs["n_blades"]
    head = f"{'hub ' + str(nb) + '/rev':<11}{'%':>8}{'lb, ft lb':>12}"
    head += f"{'paper %':>10}" if paper else ""
    lines += ["", head]
    amplitudes = [*ds.hub_force_amplitude.values, *ds.hub_moment_amplitude.values]
    units = [ds.hub_force_amplitude.units] * 3 + [ds.hub_moment_amplitude.units] * 3
    for c, pct, amp, unit in zip(
        ds.component.values, ds.hub_vibration.values, amplitudes, units, strict=True
    ):
        line = f"{c:<11}{pct:8.3f}{amp:10.1f} {unit:<5}"
        if paper:
            line += f"{paper['percent'][c]:8.3f}"
        lines.append(line)
    steady = f"Fz0 = {float(ds.Fz0):.0f} lb, Mz0 = {float(ds.Mz0):.0f} ft lb"
    if paper:
        steady += (
            f" (paper {paper['table']}: Fz0 = {paper['Fz0_lb']:.0f} lb, "
            f"Mz0 = {paper['Mz0_ftlb']:.0f} ft lb)"
        )
    lines += [steady]
    return "\n".join(lines + _root_load_report(ds))


def _options_line(ds):
    """The model options a solution used beyond the paper's model, as one line (or none)."""
    used = (
        []
        if ds.attrs.get("model_aerodynamics", "quasi-steady") == "quasi-steady"
        else [f"{ds.attrs['model_aerodynamics']} aerodynamics"]
    )
    if ds.attrs.get("model_aerodynamics_inflow_response", "wagner") != "wagner":
        used[-1] += f" ({ds.attrs['model_aerodynamics_inflow_response']} inflow response)"
    names = ("pitch_rate", "apparent_mass", "tip_loss", "compressibility", "radial_inertia")
    used += [name.replace("_", " ") for name in names if ds.attrs.get(f"model_{name}")]
    if ds.attrs.get("model_damping", "none") != "none":
        used.append(f"{ds.attrs['model_damping']} structural damping")
    return [f"model options beyond the paper's: {', '.join(used)}"] if used else []


def _root_load_report(ds):
    """Lines of the 1–5/rev blade root-load amplitudes (1e4 × nondimensional) beside Table 2b.

    Table 2b's printed numbers are set beside 1e4 × our nondimensional loads, a scale of the
    same order; the reading that rebuilds Table 2a (forces 1e-3 m0Ω²R², moments
    1e-3 m0Ω²R² · ft; docs/model.md §5) is ten times this one for the forces and 0.62 of it for
    the moments. Its signs are not defined in its text: the ratios between harmonics, which do
    not depend on the reading, are what compares, so each row also gives the n/rev amplitude
    over the 1/rev.
    """
    import numpy as np

    from aeroelastic.app.paper import paper_tables
    from aeroelastic.results.solution import stacked_loads

    harmonics = [n for n in range(1, 6) if n in ds.harmonic.values]
    nd = stacked_loads(ds, "root", nondimensional=True).sel(harmonic=harmonics)
    ours = 1e4 * np.hypot(nd.sel(part="cos"), nd.sel(part="sin"))
    paper = None
    if abs(ds.attrs["mu"] - 0.30) < 1e-9 and ds.attrs["inflow_model"] == "free-wake":
        paper = paper_tables()["table2b"]
    head = f"{'root load':<10}{'':<7}" + "".join(f"{f'{n}/rev':>9}" for n in harmonics)
    lines = [
        "",
        "blade root loads, amplitude x 1e4 (m0 Omega^2 R^2 forces, m0 Omega^2 R^3 moments)",
    ]
    lines += [head + f"{'  n/rev over 1/rev':<20}"]
    for c in nd.root_component.values:
        rows = [("ours", ours.sel(root_component=c).values)]
        if paper is not None:
            rows.append(("T.2b", np.abs(np.asarray(paper[c], dtype=float))[: len(harmonics)]))
        for label, values in rows:
            ratio = " ".join(f"{v / values[0]:.2f}" for v in values[1:]) if values[0] else "-"
            name = c if label == "ours" else ""
            lines.append(
                f"{name:<10}{label:<7}" + "".join(f"{v:9.2f}" for v in values) + f"  {ratio}"
            )
    if paper is not None:
        lines += [
            "Table 2b: |printed value|, in a unit the paper leaves ambiguous (docs/model.md",
            "sec. 5, aeroelastic/data/reference/paper_tables.toml): the two rows' amplitudes are",
            "not on one scale; compare their n/rev over 1/rev ratios",
        ]
    return lines


def _int_list(text):
    """Parse "2,3" into a list of integers."""
    try:
        return [int(item) for item in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected integers, e.g. 2,3") from None


#: Default K(psi)/Kbar bounds of rotorvib optimize: the device keeps at least a tenth of its
#: baseline stiffness (a spring, never a negative one) and at most ten times it; the paper's
#: optima stay within 35-160 %, so these bind only where an unbounded optimum is unphysical.
DEFAULT_BOUNDS = (0.1, 10.0)


def _bounds_pair(text):
    """Parse "LO,HI" into two finite floats (their order and range are the optimisation's
    check: 0 <= LO < 1 < HI)."""
    try:
        lo, hi = (float(item) for item in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LO,HI, e.g. 0.35,1.6") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise argparse.ArgumentTypeError(
            f"{text!r}: LO and HI must be finite numbers, 0 <= LO < 1 < HI"
        )
    return lo, hi


@command(
    "optimize",
    help="optimal multicyclic control (device stiffness, HHC or IBC) for minimum N_b/rev hub loads",
)
def optimize_command(parser):
    from aeroelastic.aero.inflow import INFLOW_MODELS
    from aeroelastic.control.optimize import CONTROL_KINDS

    _add_rotor_argument(parser)
    parser.add_argument("--mu", type=float, required=True, help="advance ratio, 0 to 0.5")
    parser.add_argument(
        "--inflow", choices=sorted(INFLOW_MODELS), default="drees", help="inflow model"
    )
    parser.add_argument(
        "--control",
        choices=CONTROL_KINDS,
        default="stiffness",
        help="the input: device stiffness (semi-active), swashplate higher-harmonic pitch (hhc) "
        "or individual blade pitch (ibc)",
    )
    parser.add_argument(
        "--devices",
        default=None,
        help="controlled devices, comma-separated, stiffness only (default: flap,lag)",
    )
    parser.add_argument(
        "--harmonics",
        type=_int_list,
        default=None,
        help="stiffness harmonics of every device (default: the paper's, 2,3 for flap and lag, "
        "3,4 for torsion), or the rotating-frame pitch harmonics (hhc: N_b-1,N_b,N_b+1, the "
        "default all three; ibc: any of 2 ... N_b+2, default all)",
    )
    parser.add_argument(
        "--input-weight",
        type=float,
        default=None,
        help="the paper's W_k, W_k = W I (default: 1 for stiffness, 0.01 for pitch in deg)",
    )
    parser.add_argument(
        "--bounds",
        type=_bounds_pair,
        default=None,
        metavar="LO,HI",
        help="keep K(psi)/Kbar within LO,HI at every azimuth, stiffness only (fractions of "
        "Kbar, finite, 0 <= LO < 1 < HI: a device stiffness cannot be negative; a value "
        "starting with '-' needs the form --bounds=LO,HI) (default: "
        f"{DEFAULT_BOUNDS[0]},{DEFAULT_BOUNDS[1]})",
    )
    parser.add_argument(
        "--unbounded",
        action="store_true",
        help="the paper's unbounded optimum (Eq. 11), where K(psi) may go negative",
    )
    parser.add_argument("--iterations", type=_positive_int, default=3, help="control updates")
    parser.add_argument(
        "--workers", type=_positive_int, default=None, help="worker processes (default: all cores)"
    )
    _add_model_arguments(parser)
    _add_output_arguments(parser, "control dataset")
    parser.add_argument(
        "--schedule-out",
        help="write the optimal stiffness schedule to this TOML file "
        "(what rotorvib solve --stiffness reads)",
    )

    def run(args):
        from aeroelastic.control.dataset import optimal_schedule
        from aeroelastic.control.optimize import optimize_control
        from aeroelastic.executor import SerialExecutor, local_pool
        from aeroelastic.flight import FlightCondition
        from aeroelastic.results.netcdf_io import write_dataset, write_text
        from aeroelastic.structure.schedule_file import schedule_to_toml

        outputs = [("--out", args.out), ("--schedule-out", args.schedule_out)]
        _check_outputs(parser, args.overwrite, outputs)
        try:
            flight = FlightCondition(mu=args.mu)
        except ValueError as exc:
            parser.error(str(exc))
        pitch = args.control != "stiffness"
        if pitch:
            given = {
                "--devices": args.devices is not None,
                "--bounds": args.bounds is not None,
                "--unbounded": args.unbounded,
                "--schedule-out": args.schedule_out is not None,
            }
            for option in (o for o, used in given.items() if used):
                parser.error(f"{option}: only with --control stiffness (device stiffness)")
            inputs = _pitch_harmonics(args.control, args.harmonics, args.rotor)
        else:
            paper_harmonics = {"flap": [2, 3], "lag": [2, 3], "torsion": [3, 4]}
            devices = _distinct_names("--devices", args.devices or "flap,lag")
            inputs = {d: args.harmonics or paper_harmonics.get(d, []) for d in devices}
        executor = None
        if args.workers is not None:
            executor = SerialExecutor() if args.workers == 1 else local_pool(args.workers)
        try:
            ds = optimize_control(
                args.rotor,
                flight,
                args.control,
                inputs=inputs,
                inflow=args.inflow,
                input_weight=args.input_weight,
                bounds=None if args.unbounded or pitch else args.bounds or DEFAULT_BOUNDS,
                iterations=args.iterations,
                executor=executor,
                progress=True,
                options=_model_options(args),
            )
        finally:
            if executor is not None:
                executor.shutdown()
        print(_pitch_report(ds) if pitch else _optimize_report(ds))
        if args.out:
            _write("--out", args.out, write_dataset, ds)
        if args.schedule_out:
            _write(
                "--schedule-out",
                args.schedule_out,
                write_text,
                schedule_to_toml(optimal_schedule(ds)),
            )
            print(f"(rotorvib solve --stiffness {args.schedule_out} applies it)")
        return 0

    return run


def _pitch_harmonics(kind, harmonics, rotor):
    """The pitch harmonics of ``--harmonics`` for ``kind`` (None: all that it allows), checked
    where they enter: a bad list is one line naming the flag and the allowed values."""
    from aeroelastic.control.pitch_inputs import PitchInputs
    from aeroelastic.structure.rotor import Rotor, load_rotor

    rotor = rotor if isinstance(rotor, Rotor) else load_rotor(rotor)
    try:
        layout = PitchInputs.from_harmonics(kind, harmonics, rotor.main_rotor.n_blades)
    except InputError as exc:
        given = ",".join(map(str, harmonics))
        raise InputError(f"--harmonics {given} (--control {kind}): {exc}") from None
    return list(layout.harmonics)


def _power_lines(ds):
    """Rotor power change and, for each controlled device, its loads and power."""
    lines = [
        f"rotor power: {float(ds.rotor_power_baseline) / 1e3:.2f} kW at baseline, change "
        f"Omega dQ = {float(ds.rotor_power_change):+.1f} W"
    ]
    if "device_power" in ds:
        for d in ds.device.values:
            lines.append(
                f"{d} device: mean power to the blade {float(ds.device_power.sel(device=d)):+.2f} W"
            )
        for d in ds.link_device.values:
            lines.append(
                f"{d} device: peak force {float(ds.device_force_peak.sel(link_device=d)):.0f} lb "
                f"(baseline {float(ds.device_force_peak_baseline.sel(link_device=d)):.0f} lb), "
                f"peak stroke {float(ds.device_stroke_peak.sel(link_device=d)):.3f} in"
            )
    return lines


def _pitch_report(ds):
    """Text report of a pitch (HHC/IBC) optimum: inputs in deg, J, hub loads, actuator power."""
    status = "converged" if ds.attrs["converged"] else "iteration budget reached"
    lines = [
        f"{ds.attrs['rotor']}: mu = {ds.attrs['mu']}, {ds.attrs['inflow_model']} inflow, "
        f"{ds.attrs['control']} inputs {ds.attrs['inputs']}, W_k = {ds.attrs['input_weight_Wk']}; "
        f"{ds.attrs['iterations_run']} iterations ({status})",
        "",
        f"{'harmonic':>9}{'ampl. deg':>11}{'phase deg':>11}   (theta_n cos(n psi - phi_n))",
    ]
    for n, amp, phase in zip(
        ds.pitch_harmonic.values, ds.pitch_amplitude.values, ds.pitch_phase.values, strict=True
    ):
        lines.append(f"{f'{n}/rev':>9}{amp:11.3f}{phase:11.1f}")
    lines.append(f"peak |dtheta(psi)| = {float(ds.pitch_input_peak):.3f} deg")
    if "swashplate_input" in ds:
        sw = ds.swashplate_input.values
        lines.append(
            "swashplate N_b/rev (cos, sin) deg: "
            + ", ".join(
                f"{k} ({c:+.3f}, {s:+.3f})"
                for k, (c, s) in zip(ds.swashplate_control.values, sw, strict=True)
            )
        )
    lines += ["", f"{'iteration':<10}{'J_z':>9}{'J_u':>9}{'J_z linear':>12}"]
    lines += [
        f"{int(k):<10}{jz:9.2f}{ju:9.2f}{jp:12.2f}"
        for k, jz, ju, jp in zip(
            ds.iteration.values, ds.J_z.values, ds.J_u.values, ds.J_z_predicted.values, strict=True
        )
    ]
    nb = ds.attrs["n_blades"]
    lines += ["", f"{'hub ' + str(nb) + '/rev':<11}{'base %':>9}{'ctrl %':>9}{'change %':>10}"]
    for c in ds.component.values:
        lines.append(
            f"{c:<11}{float(ds.hub_vibration_baseline.sel(component=c)):9.3f}"
            f"{float(ds.hub_vibration_controlled.sel(component=c)):9.3f}"
            f"{float(ds.hub_vibration_change.sel(component=c)):10.1f}"
        )
    lines += ["", "actuator power of the higher-harmonic pitch, M_pitch d(dtheta)/dt [W]:"]
    for where in ds.power_sum.values:
        mean, positive, peak = (
            float(ds[f"actuator_power_{name}"].sel(power_sum=where))
            for name in ("mean", "mean_positive", "peak")
        )
        lines.append(
            f"  {where:<6} mean {mean:+9.2f}  mean of positive part {positive:9.2f}  "
            f"peak {peak:9.2f}"
        )
    lines.append(
        f"peak pitch moment {float(ds.pitch_moment_peak_controlled):.1f} ft lb (baseline "
        f"{float(ds.pitch_moment_peak_baseline):.1f})"
    )
    return "\n".join([*lines, *_power_lines(ds)])


def _paper_optimum(devices, mu):
    """The paper's optimal-input table for these devices at this μ (Tables 3, 4, 6), or None."""
    from aeroelastic.app.paper import paper_tables

    names = {("flap",): "table3", ("lag",): "table4", ("flap", "lag"): "table6"}
    if abs(mu - 0.30) > 1e-9 or tuple(devices) not in names:
        return None
    key = names[tuple(devices)]
    table = paper_tables()[key]
    prefix = (lambda d: "") if len(devices) == 1 else (lambda d: f"{d}_")
    inputs = {
        (d, int(n)): (amp, table[f"{prefix(d)}phase_deg"][n])
        for d in devices
        for n, amp in table[f"{prefix(d)}amplitude_pct"].items()
    }
    return {
        "table": f"Table {key[5:]}",
        "J_z": table["J_z"],
        "inputs": inputs,
        "hub_change": table.get("hub_change_pct", {}),
        "range": table.get("stiffness_range_pct"),
    }


def _optimize_report(ds):
    """Text report: optimal inputs beside the paper's table, J per iteration, hub loads."""
    import numpy as np

    devices = list(ds.device.values)
    paper = _paper_optimum(devices, ds.attrs["mu"])
    status = "converged" if ds.attrs["converged"] else "iteration budget reached"
    lines = [
        f"{ds.attrs['rotor']}: mu = {ds.attrs['mu']}, {ds.attrs['inflow_model']} inflow, inputs "
        f"{ds.attrs['inputs']}, W_k = {ds.attrs['input_weight_Wk']}, bounds "
        f"{ds.attrs['bounds']}; {ds.attrs['iterations_run']} iterations ({status})",
    ]
    if paper:
        lines.append(f"paper: {paper['table']} (free wake, mu = 0.3)")
    head = f"{'device':<9}{'harmonic':>9}{'ampl. %':>10}{'phase deg':>11}"
    head += f"{'paper %':>10}{'paper deg':>11}" if paper else ""
    lines += ["", head]
    for d in devices:
        for n in ds.device_harmonic.values:
            amp = float(ds.amplitude.sel(device=d, device_harmonic=n))
            if np.isnan(amp):
                continue
            line = f"{d:<9}{f'{n}/rev':>9}{amp:10.1f}"
            line += f"{float(ds.phase.sel(device=d, device_harmonic=n)):11.1f}"
            if paper and (d, int(n)) in paper["inputs"]:
                p_amp, p_phase = paper["inputs"][(d, int(n))]
                line += f"{p_amp:10.1f}{p_phase:11.1f}"
            lines.append(line)
    lines += ["", f"{'iteration':<10}{'J_z':>9}{'J_u':>9}{'J_z linear':>12}"]
    lines += [
        f"{int(k):<10}{jz:9.2f}{ju:9.2f}{jp:12.2f}"
        for k, jz, ju, jp in zip(
            ds.iteration.values,
            ds.J_z.values,
            ds.J_u.values,
            ds.J_z_predicted.values,
            strict=True,
        )
    ]
    if paper:
        lines.append(f"paper {paper['table']}: J_z = {paper['J_z']}")
    nb = ds.attrs["n_blades"]
    head = f"{'hub ' + str(nb) + '/rev':<11}{'base %':>9}{'ctrl %':>9}{'change %':>10}"
    lines += ["", head + (f"{'paper %':>9}" if paper else "")]
    for c in ds.component.values:
        line = f"{c:<11}{float(ds.hub_vibration_baseline.sel(component=c)):9.3f}"
        line += f"{float(ds.hub_vibration_controlled.sel(component=c)):9.3f}"
        line += f"{float(ds.hub_vibration_change.sel(component=c)):10.1f}"
        if paper and c in paper["hub_change"]:
            line += f"{paper['hub_change'][c]:9.0f}"
        lines.append(line)
    lines.append("")
    for d in devices:
        line = (
            f"K(psi)/Kbar of the {d} device: {float(ds.stiffness_min.sel(device=d)):.1f} to "
            f"{float(ds.stiffness_max.sel(device=d)):.1f} %"
        )
        if paper and paper["range"] and len(devices) == 1:
            line += f" (paper: {paper['range'][0]} to {paper['range'][1]} %)"
        lines.append(line)
    return "\n".join([*lines, *_power_lines(ds)])


def _mu_change(text):
    """Parse "STEP:MU" into (int, float)."""
    try:
        step, mu = text.split(":")
        return int(step), float(mu)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected STEP:MU, e.g. 10:0.35") from None


def _fraction(text):
    """A relaxation α in (0, 1]."""
    value = _parsed(text, float)
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number in (0, 1]")
    return value


def _percentage_up_to(top, of=""):
    """An argparse type: a percentage (``of`` what, for the message) in [0, top]."""

    def percentage(text):
        value = _parsed(text, float)
        if not 0.0 <= value <= top:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a percentage{of} in [0, {top:g}]")
        return value

    return percentage


@command("control-loop", help="closed-loop adaptive stiffness control, step by step")
def control_loop_command(parser):
    from aeroelastic.aero.inflow import INFLOW_MODELS
    from aeroelastic.app.studies.closed_loop import INITIAL_TRANSFERS, MAX_DITHER_PERCENT, STEPS
    from aeroelastic.control.closed_loop import DEFAULT_ALPHA, MAX_SEED

    _add_rotor_argument(parser)
    parser.add_argument("--mu", type=float, required=True, help="advance ratio, 0 to 0.5")
    parser.add_argument(
        "--inflow", choices=sorted(INFLOW_MODELS), default="drees", help="inflow of the plant"
    )
    parser.add_argument("--steps", type=_positive_int, default=STEPS, help="control updates")
    parser.add_argument(
        "--alpha", type=_fraction, default=DEFAULT_ALPHA, help="relaxation of the update, (0, 1]"
    )
    parser.add_argument(
        "--noise",
        type=_percentage_up_to(100.0),
        default=0.0,
        help="measurement noise on z, %% of each baseline |z0| (Gaussian, seeded)",
    )
    parser.add_argument(
        "--seed",
        type=_integer_up_to(MAX_SEED, "2**63 - 1"),
        default=0,
        help="seed of the noise and the dither",
    )
    parser.add_argument(
        "--dither",
        type=_percentage_up_to(MAX_DITHER_PERCENT, " of Kbar"),
        default=0.0,
        help="random-sign dither added to every input for the T identification, %% of Kbar, "
        "0 to 25 (default 0)",
    )
    parser.add_argument(
        "--plant-scatter",
        type=_percentage_up_to(100.0),
        default=0.0,
        help="the scatter of the plant's own outputs the T filter assumes, %% of each |z0| "
        "(default 0)",
    )
    parser.add_argument(
        "--mu-change",
        type=_mu_change,
        action="append",
        default=[],
        metavar="STEP:MU",
        help="change the advance ratio to MU from STEP on (repeatable)",
    )
    parser.add_argument(
        "--initial-T",
        choices=INITIAL_TRANSFERS,
        default="exact",
        help="T to start from: identified on this plant, or under Drees inflow",
    )
    parser.add_argument(
        "--fixed-T", action="store_true", help="keep the initial T (no on-line identification)"
    )
    parser.add_argument(
        "--open-loop",
        action="store_true",
        help="also compute the open-loop optimum (rotorvib optimize, 3 iterations) to compare",
    )
    parser.add_argument(
        "--no-reference-T",
        action="store_true",
        help="skip identifying the true T at each condition (one solve per input each; the T "
        "error is then not reported)",
    )
    parser.add_argument("--devices", default="flap,lag", help="controlled devices, comma-separated")
    parser.add_argument(
        "--harmonics",
        type=_int_list,
        default=None,
        help="stiffness harmonics of every device (default: the paper's, 2,3 for flap and lag, "
        "3,4 for torsion)",
    )
    parser.add_argument(
        "--input-weight", type=float, default=1.0, help="the paper's W_k (W_k = W I)"
    )
    parser.add_argument(
        "--quick", action="store_true", help="the studies' reduced temporal resolution"
    )
    _add_output_arguments(parser, "closed-loop dataset")
    parser.add_argument(
        "--figure",
        help="write the J_z-against-step figure to this file (its extension the format: png, "
        "pdf, svg, ...)",
    )

    def run(args):
        from aeroelastic.app.plots import plot_closed_loop
        from aeroelastic.app.studies.cases import QUICK_SETTINGS
        from aeroelastic.app.studies.closed_loop import closed_loop_run
        from aeroelastic.flight import FlightCondition
        from aeroelastic.results.netcdf_io import save_figure, write_dataset

        outputs = [("--out", args.out), ("--figure", args.figure)]
        _check_outputs(parser, args.overwrite, outputs, figures={"--figure"})
        for flag, mu in (("--mu", args.mu), *(("--mu-change", m) for _, m in args.mu_change)):
            try:
                FlightCondition(mu=mu)
            except ValueError as exc:
                parser.error(f"{flag}: {exc}")
        for step, _ in args.mu_change:
            if not 1 <= step <= args.steps:
                parser.error(f"--mu-change {step}:...: the step must be in [1, {args.steps}]")
        paper_harmonics = {"flap": [2, 3], "lag": [2, 3], "torsion": [3, 4]}
        devices = _distinct_names("--devices", args.devices)
        inputs = {d: args.harmonics or paper_harmonics.get(d, []) for d in devices}
        ds = closed_loop_run(
            args.rotor,
            args.mu,
            args.inflow,
            steps=args.steps,
            alpha=args.alpha,
            inputs=inputs,
            input_weight=args.input_weight,
            noise_percent=args.noise,
            plant_scatter_percent=args.plant_scatter,
            dither_percent=args.dither,
            seed=args.seed,
            mu_changes=sorted(args.mu_change),
            initial_transfer=args.initial_T,
            identify=not args.fixed_T,
            settings=QUICK_SETTINGS if args.quick else None,
            open_loop=args.open_loop,
            reference_transfer=not args.no_reference_T,
            progress=True,
        )
        print(_control_loop_report(ds))
        if args.out:
            _write("--out", args.out, write_dataset, ds)
        if args.figure:
            _write("--figure", args.figure, save_figure, plot_closed_loop(ds))
        return 0

    return run


def _control_loop_report(ds):
    """Text report: the run's options, J_z / J_u / T error per step, the open-loop J_z."""
    lines = [
        f"{ds.attrs['rotor']}: {ds.attrs['inflow_model']} inflow, inputs {ds.attrs['inputs']}, "
        f"alpha = {ds.attrs['alpha']}, T from {ds.attrs['initial_transfer']} "
        f"({ds.attrs['identification']}), noise {ds.attrs['noise_percent']} %, dither "
        f"{ds.attrs.get('dither_percent', 0.0)} % of Kbar",
        f"plant: {ds.attrs['plant']}",
        "",
        f"{'step':<6}{'mu':>7}{'J_z':>10}{'J_z meas.':>11}{'J_u':>9}{'T error':>9}",
    ]
    for k in ds.step.values:
        one = ds.sel(step=k)
        lines.append(
            f"{int(k):<6}{float(one.mu_k):7.3f}{float(one.J_z_k):10.3f}"
            f"{float(one.J_z_measured_k):11.3f}{float(one.J_u_k):9.3f}{float(one.T_error_k):9.3f}"
        )
    open_loop = float(ds.J_z_open_loop)
    if open_loop == open_loop:  # not NaN
        lines.append(f"open-loop optimum (rotorvib optimize): J_z = {open_loop:.3f}")
    return "\n".join(lines)


@command("reproduce", help="run the paper's studies; write netCDF, figures and report.md")
def reproduce_command(parser):
    from aeroelastic.aero.inflow import INFLOW_MODELS

    parser.add_argument("--quick", action="store_true", help="reduced resolution (minutes)")
    parser.add_argument(
        "--inflow",
        choices=sorted(INFLOW_MODELS),
        default="free-wake",
        help="inflow of the mu = 0.3 studies (default: the paper's free wake)",
    )
    parser.add_argument("--out", required=True, help="output directory (a rerun resumes there)")
    parser.add_argument(
        "--workers", type=_positive_int, default=None, help="worker processes (default: all cores)"
    )
    from aeroelastic.app.reproduce import STUDIES

    parser.add_argument(
        "--studies",
        default=None,
        help=f"comma-separated subset of the studies (default: all): {', '.join(STUDIES)}",
    )

    def run(args):
        from aeroelastic.app.paper import inflow_note
        from aeroelastic.app.reproduce import reproduce

        names = None if args.studies is None else _distinct_names("--studies", args.studies)
        unknown = sorted(set(names or ()) - set(STUDIES))
        if unknown:
            parser.error(f"--studies {args.studies}: unknown {unknown}; allowed {list(STUDIES)}")
        _check_output_dir(parser, "--out", args.out)  # last: it creates the directory
        print(f"rotorvib reproduce: {inflow_note(args.inflow)}")
        try:
            outcomes = reproduce(
                args.out, quick=args.quick, inflow=args.inflow, workers=args.workers, names=names
            )
        except OSError as exc:  # the report (a study's own files fail as that study's error)
            where = exc.filename or args.out
            raise OutputWriteError(
                f"--out {args.out}: {where} not written ({exc.strerror or exc}); the finished "
                "studies' files are kept, a rerun resumes from them"
            ) from None
        for o in outcomes:
            status = f"FAILED: {o.error}" if o.error else "ok"
            print(f"{o.study.name:<24}{o.seconds:8.1f} s  {status}")
        print(f"wrote {Path(args.out) / 'report.md'}")
        return 1 if any(o.error for o in outcomes) else 0

    return run


def build_parser():
    """The argument parser with every registered subcommand."""
    from aeroelastic.version import __version__

    parser = argparse.ArgumentParser(
        prog="rotorvib",
        description="Rotor aeroelastic analysis with controllable-stiffness devices",
    )
    parser.add_argument("--version", action="version", version=f"rotorvib {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (help_text, configure) in COMMANDS.items():
        p = sub.add_parser(
            name,
            help=help_text,
            description=help_text,
            formatter_class=_HelpFormatter,
        )
        p.set_defaults(run=configure(p), parser=p)
    return parser


def main(argv=None):
    """Entry point of the ``rotorvib`` console script; returns the exit status."""
    args, unknown = build_parser().parse_known_args(argv)
    if unknown:  # a mistyped option: the subcommand's usage, not the top level's
        args.parser.error(f"unrecognized arguments: {' '.join(unknown)}")
    try:
        return args.run(args)
    except InputError as exc:
        print(f"rotorvib {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ConvergenceError as exc:
        print(
            f"rotorvib {args.command}: not converged: {type(exc).__name__}: {exc}", file=sys.stderr
        )
        return EXIT_NOT_CONVERGED
    except OutputWriteError as exc:
        print(f"rotorvib {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_WRITE_FAILED


if __name__ == "__main__":
    sys.exit(main())
