"""The `foamsmc` command: thin drivers over the package's modules."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from foamsmc import __version__, units
from foamsmc.characterization import COMPACTION_EXTRAPOLATION, COMPACTION_MAX_LEVELS
from foamsmc.errors import InputError
from foamsmc.outputs import Outputs, check_location
from foamsmc.study import MAX_RUNS as MAX_STUDY_RUNS     # combinations of --vary values

#: --set examples that are valid for a material card and for a case
SET_EXAMPLE = {"card": "friction.lambda='0 MPa s/m'", "case": "press.max_force='3000 kN'"}


def _add_set(p: argparse.ArgumentParser, of: str = "case") -> None:
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help=f"override a value of the {of}, validated like the file: dotted.key="
                        f"value, e.g. --set {SET_EXAMPLE[of]} (repeatable"
                        + ("; the card's keys under material." if of == "case" else "") + ")")


#: Upper bounds of the counting options (docs/refuses.md): beyond them a fit or run only
#: allocates (``--levels 100000000`` asked numpy for 763 MiB) without describing more.
MAX_LEVELS = COMPACTION_MAX_LEVELS
MAX_PROCESSORS = 1024      # as numerics.foam.processors


def _output_path(text: str) -> Path:
    """-o's value: a path, not an empty string (which Path reads as the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a folder or file name, got an empty string "
                                         "(give . for the current folder where a command "
                                         "writes files into one)")
    return Path(text)


_output_path.__name__ = "path"


def _add_output(p: argparse.ArgumentParser, default: Path | None = None,
                what: str = "output folder") -> None:
    p.add_argument("-o", "--output", type=_output_path, default=default,
                   help=what + (f" (default {default})" if default is not None else ""))
    p.add_argument("--overwrite", action="store_true", help="replace results written before")


def _add_quiet(p: argparse.ArgumentParser, what: str = "nothing but errors and warnings") -> None:
    p.add_argument("-q", "--quiet", action="store_true", help=f"print {what}")


def _quantity(dimension: str, positive: bool = False):
    def parse(text: str) -> float:
        try:
            value = units.parse(text, dimension)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        if positive and value <= 0:
            raise argparse.ArgumentTypeError(f"expected a positive {dimension}, got {text!r}")
        return value
    parse.__name__ = dimension
    return parse


def _count(low: int, high: int):
    """A whole number from ``low`` to ``high``: every count option has both bounds."""
    def parse(text: str) -> int:
        try:
            value = int(text) if len(text) <= 20 else None
        except ValueError:
            value = None
        if value is None or not low <= value <= high:
            raise argparse.ArgumentTypeError(f"expected a whole number of at least {low} and "
                                             f"at most {high}, got {text[:40]!r}")
        return value
    parse.__name__ = "count"
    return parse


def _card_inputs(card: str | Path, base: Path | None = None, material=None) -> list[Path]:
    """The files a material card is read from: the card (unless built in) and its EOS table
    files. ``base``: the folder a case names the card from."""
    from foamsmc.config.material import CARDS, card_path
    p = Path(card)
    try:
        path = card_path(base / p if base is not None and (base / p).exists() else card)
    except InputError:
        return []
    out = [] if path.resolve().parent == CARDS.resolve() else [path]
    if material is not None:
        out += [path.parent / t.file for t in material.compaction.tables.values() if t.file]
    return out


def _case_inputs(case_file: Path, case) -> list[Path]:
    """The files a case is read from (output folders must not hold them: --overwrite would
    delete them): the case, its card and the card's tables, an orientation file."""
    from foamsmc.config.yamlio import Document
    files = [Path(case_file)]
    material = Document.read(case_file).data.get("material")
    if isinstance(material, str):
        files += _card_inputs(material, Path(case_file).parent, case.material)
    orientation = case.fibers.initial_orientation
    if orientation != "planar_isotropic":
        files.append(Path(orientation))
    return files


def _fit_inputs(a) -> list[Path]:
    files = list(a.csv) if isinstance(a.csv, list) else [a.csv]
    return files + [Path(p) for p in (getattr(a, "reference", None),
                                      getattr(a, "paper_curve", None)) if p]


def _data_error(name: str, files, exc: Exception) -> InputError:
    """A fit's numerical failure on data that passed the checks, as bad input."""
    return InputError(f"the data cannot determine the {name} fit ({exc}); nothing was written",
                      file=" ".join(map(str, files)))


# ---------------------------------------------------------------- fit
def _fit(a, name: str, run) -> None:
    """Run a fit into a temporary folder; its NAME_fit.* join the output folder at the end."""
    import numpy as np
    out = Outputs(a.output, files=[f"{name}_fit{e}" for e in (".yaml", ".png", ".txt")],
                  overwrite=a.overwrite, inputs=_fit_inputs(a))
    with out.writing() as tmp:
        try:
            result = run(tmp)
        except InputError:
            raise
        except (ValueError, ArithmeticError, IndexError, np.linalg.LinAlgError) as exc:
            raise _data_error(name, a.csv if isinstance(a.csv, list) else [a.csv],
                              exc) from None
    print(result.report)
    print(f"\nwrote {a.output}/{result.name}_fit.yaml, .png, .txt")


def cmd_fit_viscosity(a) -> None:
    from foamsmc.characterization import viscosity
    _fit(a, "viscosity", lambda out: viscosity.run(a.csv, out, paper_curve=a.paper_curve,
                                                   shear_rate_0=a.shear_rate_0))


def cmd_fit_compaction(a) -> None:
    from foamsmc.characterization import compaction
    _fit(a, "compaction", lambda out: compaction.run(a.csv, out, reference=a.reference,
                                                     p_max=a.p_max, levels=a.levels))


def cmd_fit_friction(a) -> None:
    from foamsmc.characterization import friction
    options = {"dp_min": a.min_drop, "p_covered": a.p_covered, "v0": a.v0}
    _fit(a, "friction", lambda out: friction.run(
        a.csv, out, refine=not a.paper_method, flags=friction.FLAGS,
        **{k: v for k, v in options.items() if v is not None}))


def cmd_fit_thermal(a) -> None:
    from foamsmc.characterization import thermal
    options = {"rho": a.density, "cp": a.specific_heat, "TM": a.mold_temperature,
               "T0": a.initial_temperature, "H": a.height}
    _fit(a, "thermal", lambda out: thermal.run(
        a.csv, out, flags=thermal.FLAGS, **{k: v for k, v in options.items() if v is not None}))


# ---------------------------------------------------------------- material
def cmd_material_show(a) -> None:
    from foamsmc.config.material import load_material
    from foamsmc.config.summary import describe_material
    print(describe_material(load_material(a.card, a.overrides)))


# ---------------------------------------------------------------- oned
def cmd_oned(a) -> None:
    import time

    from foamsmc.config.case import load_case
    from foamsmc.oned import output, run
    case = load_case(a.case, a.overrides)        # everything validated before anything runs
    outdir = a.output or Path("results") / case.name / "oned"
    out = Outputs(outdir, overwrite=a.overwrite,      # checked before the solve
                  inputs=_case_inputs(a.case, case))
    print(f"1D model of {case.name}: {case.numerics.oned.cells} cells, controller "
          f"{case.press.controller}")
    t0 = time.perf_counter()
    try:
        result = run(case, progress=not a.quiet)
    except RuntimeError as exc:
        raise SystemExit(f"foamsmc: error: {a.case} ({case.name}): {exc}; nothing was "
                         "written") from None
    wall = time.perf_counter() - t0
    with out.writing() as tmp:
        output.write(result, tmp, wall)
    print(output.summary(result, wall))
    print(f"wrote {outdir}/timeseries.csv, profiles.csv, results.png, force_breakdown.png, "
          "profiles.png, summary.txt")


# ---------------------------------------------------------------- compare
def cmd_compare(a) -> None:
    from foamsmc.compare import compare
    case, inputs = None, list(a.runs)
    if a.overrides and not a.case:
        raise InputError(f"--set {a.overrides[0]!r} needs --case: it overrides a value of the "
                         "case YAML given with --case (e.g. --case case.yaml --set "
                         f"{SET_EXAMPLE['case']})", key="--set")
    if a.case:
        from foamsmc.config.case import load_case
        case = load_case(a.case, a.overrides)
        inputs += _case_inputs(a.case, case)
    if a.label and len(a.label) != len(a.runs):
        raise InputError(f"{len(a.label)} --label for {len(a.runs)} runs: give one per run, "
                         "in order", key="--label")
    out = Outputs(a.output, overwrite=a.overwrite, inputs=inputs)
    with out.writing() as tmp:
        text = compare(a.runs, a.label or None, tmp, case)
    print(text)
    print(f"\nwrote {a.output}/compare.png and compare.csv")


def cmd_study(a) -> None:
    from foamsmc.study import run_study
    out = a.output or Path("results") / f"study_{a.case.stem}"
    table = run_study(a.case, a.vary, out, a.solver, a.overrides, max_runs=MAX_STUDY_RUNS)
    print((table).read_text().rstrip())
    print(f"\nwrote {table} and {out}/study.png; the runs in {out}/runs/")


# ---------------------------------------------------------------- OpenFOAM case
def cmd_build_case(a) -> None:
    from foamsmc.config.case import load_case
    from foamsmc.foam.build import LAYING_FILE, Mesh, build_case
    case = load_case(a.case, a.overrides)        # everything validated before anything is written
    outdir = a.output or Path("results") / case.name / "foam"
    # where it writes, checked before anything is drawn or rendered (build_case itself decides
    # what --overwrite may replace: a case folder it built)
    check_location(outdir, inputs=_case_inputs(a.case, case))
    if case.bundles is not None:
        t = case.material.fibers.bundle_thickness
        print("bundles: drawn, " + (f"then laid {units.to(t, 'mm'):g} mm apart (under a minute "
              "for the 600 mm charge's strip)" if t is not None else "not laid (the card has no "
              "fibers.bundle_thickness)"), flush=True)
    build_case(case, outdir, overwrite=a.overwrite)
    laying = Path(outdir) / LAYING_FILE
    if laying.is_file():
        print(laying.read_text().rstrip())
    f, mesh = case.numerics.foam, Mesh.from_case(case)
    print(f"smcFoam case of {case.name} in {outdir}: {f.dimension}, {mesh.n_cells} cells "
          f"({f.cells_x} x {mesh.ny} x {f.cells_z}), strip {units.to(f.strip_width, 'mm'):g} mm "
          f"of {units.to(case.geometry.tool_width, 'mm'):g} mm, {f.processors} processor(s)")
    print(f"next: foamsmc run {outdir}   (or {outdir}/Allrun), then foamsmc post {outdir}")


def cmd_run(a) -> None:
    from foamsmc.foam.run import FoamRunError, RunStopped, run_case
    try:
        r = run_case(a.dir, np=a.np, resume=a.resume, progress=not a.quiet)
    except FoamRunError as exc:
        raise SystemExit(f"foamsmc: error: {exc}") from None
    except (KeyboardInterrupt, RunStopped) as exc:
        what = exc if isinstance(exc, RunStopped) else "stopped by SIGINT"
        print(f"foamsmc: run {what}: the solver and its processes were stopped; the times "
              f"written so far are kept (foamsmc run {a.dir} --resume continues)",
              file=sys.stderr)
        raise SystemExit(130) from None
    switch = f", switch to force control at {r.t_switch:.3f} s" if r.t_switch is not None else ""
    print(f"smcFoam reached t = {r.time:g} s{switch} ({r.wall_time:.0f} s wall time); "
          f"next: foamsmc post {a.dir}")


def cmd_post(a) -> None:
    from foamsmc.foam.dictionary import built_case
    from foamsmc.foam.post import post_case
    results = Path(a.dir) / "results"             # renewed as a whole: not the current folder
    try:
        cwd = Path.cwd().resolve()
        holds_cwd = results.resolve() in [cwd, *cwd.parents]
    except OSError:
        holds_cwd = False
    if holds_cwd:
        raise InputError("is the current folder or holds it, and post replaces it as a whole; "
                         "run post from another folder", file=str(results))
    oned = None
    if not a.no_oned:               # the 1D model of the case as built, for the overlay
        from foamsmc.oned import run
        oned = run(built_case(a.dir), progress=False)
    out = post_case(a.dir, oned=oned)
    print((out / "summary.txt").read_text().rstrip())
    extra = [f for f in ("orientation.png", "gap.csv", "gap.png", "bundles_top.png")
             if (out / f).is_file()]
    print(f"wrote {out}/timeseries.csv, results.png"
          + (", results_vs_oned.png, oned/" if not a.no_oned else "")
          + "".join(", " + f for f in extra) + ", summary.txt")


def cmd_export(a) -> None:
    from foamsmc.foam.export import FORMATS, export
    inputs = [a.dir] + ([a.map] if a.map else [])
    if a.output is not None:          # checked before the run is read (seconds for a large one)
        path = Path(a.output)
        if path.suffix != FORMATS[a.format]:
            raise InputError(f"a {a.format} file ends in {FORMATS[a.format]}", file=str(path),
                             key="-o/--output")
        names = [path.name] + ([path.stem + "_orientation.csv"] if a.format == "abaqus" else [])
        Outputs(path.parent, files=names, overwrite=a.overwrite, inputs=inputs)
    elif Path(a.dir).is_dir():
        check_location(Path(a.dir) / "results", files=[], inputs=[a.map] if a.map else [])
    for path in export(a.dir, a.format, a.output, a.time, overwrite=a.overwrite, onto=a.map,
                       method=a.method, mesh_unit=a.mesh_unit):
        print(f"wrote {path}")


# ---------------------------------------------------------------- report
def cmd_report(a) -> None:
    import numpy as np

    from foamsmc.characterization.overview import MEASURED, characterization_report
    from foamsmc.config.material import load_material
    material = load_material(a.card, a.overrides)       # (checked first: the card's message)
    inputs = [Path(a.data) / f for f in MEASURED.values()] + _card_inputs(a.card,
                                                                          material=material)
    out = Outputs(a.output, overwrite=a.overwrite, inputs=inputs)
    with out.writing() as tmp:
        try:
            characterization_report(a.data, tmp, card=a.card, overrides=a.overrides)
        except InputError:
            raise
        except (ValueError, ArithmeticError, IndexError, np.linalg.LinAlgError) as exc:
            raise _data_error("characterization", [a.data], exc) from None
    print(f"wrote {a.output}/report.txt and its figures")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="foamsmc",
        description="Compression molding of Sheet Molding Compound: material models, "
                    "characterization fits, 1D press-rheometer model, OpenFOAM case pipeline.")
    ap.add_argument("--version", action="version", version=f"foamsmc {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    # fit
    fit = sub.add_parser("fit", help="fit material-card parameters to measurements",
                         description="Fit material parameters; each fit writes NAME_fit.yaml "
                                     "(a material-card fragment), NAME_fit.png and NAME_fit.txt.")
    fsub = fit.add_subparsers(dest="fit", required=True, metavar="MODEL")

    p = fsub.add_parser("viscosity", help="Cross-WLF-like viscosity from rheometer data",
                        description="Fit D1, n, T*, alpha1, alpha2 (gamma_dot_0 fixed) to a CSV with "
                                    "columns temperature_C, specimen, shear_rate_1_per_s, "
                                    "viscosity_kPa_s.")
    p.add_argument("csv", type=Path, help="the rheometer data")
    p.add_argument("--paper-curve", type=Path, help="CSV of a reference curve to compare with "
                   "(temperature_C, shear_rate_1_per_s, viscosity_kPa_s)")
    p.add_argument("--shear-rate-0", type=_quantity("rate", positive=True), default=0.1,
                   help="fixed transition shear rate (default 0.1 1/s)")
    _add_output(p, Path("results/fit"))
    _add_quiet(p)
    p.set_defaults(func=cmd_fit_viscosity)

    p = fsub.add_parser("compaction", help="compaction EOS table from 100 %% coverage trials",
                        description="Average compaction trials (CSV: trial, hencky_strain, "
                                    "pressure_bar) at fixed pressure levels into an EOS table.")
    p.add_argument("csv", type=Path, help="the compaction data (hencky_strain, pressure_bar)")
    p.add_argument("--reference", type=Path, help="CSV (hencky_strain, pressure_bar) to compare with")
    p.add_argument("--p-max", type=_quantity("pressure", positive=True), default=120e5,
                   help="highest pressure level (default 120 bar); at most "
                        f"{COMPACTION_EXTRAPOLATION:g} times the highest pressure of every "
                        "trial")
    p.add_argument("--levels", type=_count(2, MAX_LEVELS), default=20,
                   help=f"number of pressure levels, 2 to {MAX_LEVELS} (default 20)")
    _add_output(p, Path("results/fit"))
    _add_quiet(p)
    p.set_defaults(func=cmd_fit_compaction)

    p = fsub.add_parser("friction", help="power-law mold friction from sensor pressures",
                        description="Friction stress from pressure differences of adjacent "
                                    "sensors in plug flow (CSV: time_s, gap_mm, p_<x>mm_bar ...); "
                                    "fits lambda and m.")
    p.add_argument("csv", type=Path, nargs="+", help="one CSV per trial (pooled)")
    p.add_argument("--min-drop", help="use sensor pairs whose pressure drop exceeds this "
                   "(default '5 bar')")
    p.add_argument("--p-covered", help="both sensors of a pair must read at least this "
                   "(default '1 bar'): the flow front has passed them")
    p.add_argument("--v0", help="reference velocity of the law (default '1 mm/s')")
    p.add_argument("--paper-method", action="store_true",
                   help="evaluate tau at the pair's mid-point only, as the paper does (biased "
                        "by about -4 %% in lambda); the default refines against the law "
                        "averaged over each pair")
    _add_output(p, Path("results/fit"))
    _add_quiet(p)
    p.set_defaults(func=cmd_fit_friction)

    p = fsub.add_parser("thermal", help="conductivity and gap conductance from thermocouples",
                        description="Fit kappa and k of 1D conduction with Robin contact at the "
                                    "mold and an adiabatic top to thermocouple histories.")
    p.add_argument("csv", type=Path, help="time_s and one T_<height>mm_C column per thermocouple")
    p.add_argument("--density", help="stack density (default '1480 kg/m^3'; 100 to 20000 "
                   "kg/m^3, as a card's density)")
    p.add_argument("--specific-heat", help="specific heat of the stack (default '1530 J/(kg K)'; "
                   "100 to 1e5 J/(kg K), as a card's thermal.specific_heat)")
    p.add_argument("--mold-temperature", help="temperature of the molds in the trial (default "
                   "'145 degC'; -100 to 400 degC, as a case's, and at least 5 K from the initial "
                   "temperature)")
    p.add_argument("--initial-temperature", help="temperature of the stack when it "
                   "touches the mold (default '24 degC'; -100 to 400 degC)")
    p.add_argument("--height", help="stack height H (default '11 mm'; at most 200 mm, as a "
                   "case's geometry.stack_height)")
    _add_output(p, Path("results/fit"))
    _add_quiet(p)
    p.set_defaults(func=cmd_fit_thermal)

    # material
    mat = sub.add_parser("material", help="inspect material cards")
    msub = mat.add_subparsers(dest="material", required=True, metavar="ACTION")
    p = msub.add_parser("show", help="validate a card and print its values in SI and derived "
                                     "quantities", description="Validate a material card (a "
                                     "built-in name or a path) and print it.")
    p.add_argument("card", nargs="?", default="UPPH-GF-SMC",
                   help="a built-in card's name or a card file (default UPPH-GF-SMC)")
    _add_set(p, "card")
    p.set_defaults(func=cmd_material_show)

    # oned
    p = sub.add_parser("oned", help="run the 1D press-rheometer model of a case",
                       description="Solve the 1D macroscale model from first contact of the upper "
                                   "mold to end_after_switch; write timeseries.csv, profiles.csv, "
                                   "plots and a summary.")
    p.add_argument("case", type=Path, help="case YAML (see cases/)")
    _add_output(p, what="output folder (default results/CASE/oned)")
    _add_quiet(p, "no progress, no summary")
    _add_set(p)
    p.set_defaults(func=cmd_oned)

    # compare
    p = sub.add_parser("compare", help="runs side by side: paper-style figure and differences",
                       description="Force, sensor pressures and orientation of several runs "
                                   "(timeseries.csv files or their folders) in one figure, and a "
                                   "table of switch/fill times, peak forces and RMS differences "
                                   "against the first run.")
    p.add_argument("runs", nargs="+", type=Path,
                   help="timeseries.csv files or the folders holding them (1D or smcFoam)")
    p.add_argument("--label", action="append", help="a label per run, in order (repeatable)")
    p.add_argument("--case", type=Path, help="the case YAML, for F_max, the nominal pressure and the tool length (fill times)")
    _add_set(p)
    _add_output(p, Path("results/compare"))
    _add_quiet(p)
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("study", help="a parameter study of a case: every combination of values",
                       description="Run the case for every combination of the --vary values "
                                   "(1D model or smcFoam), one folder per run; a run already "
                                   "done is kept, so a study resumes and grows. Then one "
                                   "overlay figure (study.png) and a table (study.csv).")
    p.add_argument("case", type=Path, help="case YAML (see cases/)")
    p.add_argument("--vary", action="append", required=True, metavar="KEY=V1,V2,...",
                   help="a key and its values, e.g. --vary process.mold_temperature='140 degC,"
                        "150 degC' (repeatable: the combinations of all, at most "
                        f"{MAX_STUDY_RUNS} runs)")
    p.add_argument("--solver", choices=["oned", "foam"], default="oned",
                   help="the 1D model (default) or smcFoam (build-case, run, post per run)")
    p.add_argument("-o", "--output", type=_output_path,
                   help="study folder, resumed if it exists (default results/study_CASE)")
    _add_quiet(p)
    _add_set(p)
    p.set_defaults(func=cmd_study)

    # OpenFOAM case
    p = sub.add_parser("build-case", help="write the smcFoam case folder of a case",
                       description="Validate the case, then write its OpenFOAM case folder "
                                   "(mesh, fields, dictionaries, Allrun; see docs/foam.md).")
    p.add_argument("case", type=Path, help="case YAML (see cases/)")
    p.add_argument("-o", "--output", type=_output_path,
                   help="case folder (default results/CASE/foam)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing case folder built before")
    _add_quiet(p)
    _add_set(p)
    p.set_defaults(func=cmd_build_case)

    p = sub.add_parser("run", help="run a built smcFoam case (mesh, solver, progress)",
                       description="Run the case folder's Allrun: blockMesh, setFields, smcFoam "
                                   "(in parallel with --np > 1), with a progress bar of the "
                                   "simulated time; a failing step shows the end of its log.")
    p.add_argument("dir", type=Path, help="case folder written by build-case")
    p.add_argument("--np", type=_count(1, MAX_PROCESSORS),
                   help=f"processors, 1 to {MAX_PROCESSORS} (default: numerics.foam.processors)")
    p.add_argument("--resume", action="store_true",
                   help="continue from the latest time, without re-meshing")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("post", help="timeseries.csv and plots of an smcFoam run",
                       description="Convert postProcessing/press.dat into results/timeseries.csv "
                                   "(the 1D model's columns), plot it, overlay the 1D model of "
                                   "the same case and report the SMC lost through the vent. "
                                   "DIR/results is the run's own and renewed as a whole each "
                                   "time (exports written there are kept).")
    p.add_argument("dir", type=Path, help="case folder written by build-case")
    p.add_argument("--no-oned", action="store_true", help="skip the 1D model overlay")
    _add_quiet(p)
    p.set_defaults(func=cmd_post)

    p = sub.add_parser("export", help="fiber orientation per element for structural analysis",
                       description="Write the orientation tensor A and the fiber volume fraction "
                                   "of every cell at a write time (default: the latest), for "
                                   "mapping onto a part mesh: vtu (ParaView) or abaqus (.inp "
                                   "mesh plus <name>_orientation.csv per element label). SI (m).")
    p.add_argument("dir", type=Path, help="case folder written by build-case, after its run")
    p.add_argument("--format", choices=["vtu", "abaqus"], default="vtu",
                   help="vtu (ParaView) or abaqus (.inp deck and per-element CSV); default vtu")
    p.add_argument("-o", "--output", type=_output_path,
                   help="file to write (default DIR/results/orientation_<time>.vtu|.inp)")
    p.add_argument("--time", help="write time folder, e.g. 0.5 (default: the latest)")
    p.add_argument("--map", type=Path, metavar="MESH",
                   help="a part mesh (.vtu or Abaqus .inp) to map the orientation onto: x "
                        "along the tool from its closed end, z through the thickness")
    p.add_argument("--method", choices=["nearest", "volume"], default="nearest",
                   help="with --map: the cell at each element's centroid, or the volume "
                        "average over the element (default nearest)")
    p.add_argument("--mesh-unit", default="m",
                   help="with --map: the length unit of the mesh's coordinates (default m)")
    p.add_argument("--overwrite", action="store_true", help="replace files exported before")
    _add_quiet(p)
    p.set_defaults(func=cmd_export)

    # report
    p = sub.add_parser("report", help="characterization report of a material card",
                       description="Run the characterization fits on the measured data and plot "
                                   "the card's models: the main job until a case solver runs.")
    p.add_argument("--data", type=Path, default=Path("data"), help="folder of measured data")
    p.add_argument("--card", default="UPPH-GF-SMC",
                   help="a built-in card's name or a card file (default UPPH-GF-SMC)")
    _add_set(p, "card")
    _add_output(p, Path("results/characterization"))
    _add_quiet(p)
    p.set_defaults(func=cmd_report)
    return ap


def main(argv: list[str] | None = None) -> int:
    import contextlib
    import io

    args = build_parser().parse_args(argv)
    # -q: the command's own lines go; errors and warnings (stderr) stay
    quiet = getattr(args, "quiet", False) and args.command != "run"
    try:
        with contextlib.redirect_stdout(io.StringIO()) if quiet else contextlib.nullcontext():
            args.func(args)
    except InputError as exc:
        print(f"foamsmc: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
