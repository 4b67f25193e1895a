"""The ``savgs-drake`` command line.

Subcommands (``--json`` prints machine-readable output with stable keys):

* ``reproduce chapter4 [--out DIR] [--seeds ...]``: the main job, chapter 4's quarter-car study,
  passive beside QA-SAVGS: report.md, metrics.json, figures;
* ``reproduce chapter5 [--out DIR] [--seeds ...] [--length-m 1000]``: the full car, passive beside
  Q1-SAVGS and F-SAVGS on ISO roads A and C and the left-side bump;
* ``simulate --car quarter --scheme {passive,qa-savgs} --road {sine,bump,random,force-sine,
  force-random} [--seed N] [--duration S]``: one run and its metrics;
* ``simulate --car full --scheme {passive,q1-savgs,q2-savgs,f-savgs,fe-savgs,pid-savgs,fe-pid-savgs}
  --road {A..H,bump-left,flat} [--speed-kmh V] [--length-m L] [--seed N]``: a full-car run and the
  chapter-5 metrics (lists are per corner, front_left, front_right, rear_left, rear_right); or
  ``--manoeuvre {steady-cornering,step-steer,accel-brake,brake-in-turn}
  [--lateral-acceleration-m-per-s2 A]`` on the flat road, adding the attitude figures
  (``roll_angle_steady_deg``, ``roll_angle_peak_deg``, ``pitch_angle_peak_deg``,
  ``pitch_angle_peak_braking_deg``, signed in Drake's axes); ``--save FILE.npz`` on either car
  writes every logged signal under its port name with ``time_s`` (the full car's body pose as
  ``heave_m``, ``pitch_angle_rad``, ``roll_angle_rad``); ``--fault KIND:TARGET:TIME``
  (repeatable: ``link-jam:CORNER:T``, ``power-loss:CORNER:T``, ``sensor-loss:SIGNAL:T``) injects a
  fault into a SAVGS scheme and adds ``faults``, ``fault_detected_s``, ``fault_cause``,
  ``failed_corners`` (every failed corner) and ``lost_measurement`` (and ``lost_measurements``,
  every lost one, when a sensor was lost); ``--supervise`` adds them without a fault;
* ``report [--out DIR]``: trim and linearisation of both corners, table + plots;
* ``equivalent --corner {front,rear} [--angle-deg 90]``: R_SD, alpha, k_eq, c_eq, alpha/beta tables;
* ``trim --corner {front,rear} [--angle-deg 90]``: link holding torque, tyre force, residual;
* ``linearise --corner {front,rear} [--angle-deg 90] [--save FILE.npz]``: reduced LTI model;
* ``linearise --closed-loop --car {quarter,full} --scheme S [--damper-model {nonlinear,linear}]``:
  the scheme's whole nonlinear closed loop linearised at its trim (discrete): n_states, stable,
  max_abs_eigenvalue and the five least-damped modes; ``--margins`` adds ``loop_margins``, each
  link-reference loop's gain, phase, delay and disk margins (loop at a time) and the disk margin
  of all of them at once;
* ``actuator --corner {front,rear} [--profile full_car|chapter4] [--seed N]``: inner-loop
  bandwidth and a standard aggressive run on the loaded corner (limits, energy balance);
* ``sweep --scheme S [S ...] --road {A..H} (--seeds N ... | --seed-count N) [--speed-kmh V ...]
  [--length-m L] [--out FILE.json]``: many full-car cases, one row each (scalar figures); a failed
  case's row carries its error, the others finish, and the exit status is then 1;
* ``animate --car {quarter,full} --scheme S (--road R | --manoeuvre M) [--duration S] [--live]
  --out FILE.html``: the case recorded in Meshcat, one HTML file that replays it offline;
* ``diagram --car {quarter,full} --scheme S --out FILE.{dot,svg} [--max-depth 1]``: the scheme's
  block diagram (Drake's ``GetGraphvizString``; ``.svg`` through Graphviz's ``dot``);
* ``road --class {A..H} --length-m L --seed N --save FILE.csv``: an ISO 8608 profile (distance,
  left and right heights);
* ``calibrate --corner {front,rear}``: re-solve the calibrated hardpoints (prints YAML values);
* ``calibrate-damper [--class C] [--speed-kmh 100] [--length-m 1000] [--seed 0] [--check-only]``:
  the damper knees that make the nonlinear passive full car's dampers equivalent to the linear
  coefficient on the road (Table 3.4 rule), and their score (prints YAML values);
* ``design --car {quarter,full} [--plant {ours,thesis-qcl}] [--weights {retuned,thesis}]
  [--save FILE.npz]``: verified H-infinity synthesis: gamma_opt, gamma, closed-loop norm; the npz
  holds the generalised plant and the controller of the LFT;
* ``sdf --corner {front,rear}``: print the rendered SDF of a corner.

Bad arguments (a flag's value, an output path that cannot be written, a parameter file, work
estimated over an hour without ``--long-run``, a scheduler that does not answer as one, a closed
standard output) exit with status 2 and one line naming the parameter, its value and what is
allowed, before any work; a run that fails (divergence, a failed trim, an infeasible synthesis)
exits 1 with one line; Ctrl-C and SIGTERM exit 130 with one line, from the first instruction on.
"""

import argparse
import contextlib
import io
import json
import math
import os
import sys
from pathlib import Path

from savgs_drake.errors import ParameterError
from savgs_drake.studies.work import check_work


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _ranged(flag, cast, low, high, high_text=None):
    """An argparse type: ``cast`` the text, then require low <= value <= high (a clear one-line
    error naming the flag, the value and the range otherwise)."""
    kind = "an integer" if cast is int else "a number"

    def parse(text):
        try:
            value = cast(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{flag} = {text!r} is not {kind}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"{flag} = {value!r} is outside the allowed range {high_text or f'[{low}, {high}]'}")
        return value

    return parse


def _lateral_acceleration(text):
    """An argparse type: the manoeuvres' target lateral acceleration, in their own range
    (:func:`~savgs_drake.systems.manoeuvre_sources.check_lateral_acceleration`)."""
    from savgs_drake.systems.manoeuvre_sources import check_lateral_acceleration

    flag = "--lateral-acceleration-m-per-s2"
    value = _ranged(flag, float, -math.inf, math.inf)(text)
    try:
        return check_lateral_acceleration("steady-cornering", value, name=flag)
    except ParameterError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def _fault(text):
    """An argparse type: ``KIND:TARGET:TIME`` as a :class:`savgs_drake.faults.Fault`."""
    from savgs_drake.faults import parse_fault
    from savgs_drake.params import ParameterError

    try:
        return parse_fault(text)
    except ParameterError as err:
        raise argparse.ArgumentTypeError(f"--{err}") from None


def _output_file(flag, suffixes):
    """An argparse type for an output file: checked before any work (a file name ending in one of
    ``suffixes`` in an existing folder one can write in, not a folder)."""
    allowed = " or ".join(suffixes)

    def parse(text):
        from savgs_drake.atomic import check_writable, name_too_long

        path = Path(text)
        if why := name_too_long(path):  # first: the file system raises on such a name
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: {why}")
        if not text or path.is_dir():
            raise argparse.ArgumentTypeError(f"{flag} = {text!r} is a folder; give a {allowed} file name")
        if path.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: the file name must end in {allowed}")
        if not path.parent.is_dir():
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: folder does not exist")
        why = check_writable(path)
        if why:
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: {why}")
        return path

    return parse


def _output_folder(flag):
    """An argparse type for an output folder: an existing folder or a new one, under a folder
    one can write in; checked before any work."""

    def parse(text):
        path = Path(text)
        if not text:
            raise argparse.ArgumentTypeError(f"{flag} = '': give a folder name")
        if path.exists() and not path.is_dir():
            raise argparse.ArgumentTypeError(f"{flag} = {text!r} is a file, not a folder")
        base = path
        while not base.exists():
            if base.is_symlink():
                raise argparse.ArgumentTypeError(f"{flag} = {text!r}: {str(base)!r} is a symbolic "
                                                 f"link to {os.readlink(base)!r}, which does not exist")
            base = base.parent
        if not base.is_dir():
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: {str(base)!r} is a file, not a folder")
        from savgs_drake.atomic import probe_folder

        why = probe_folder(base)
        if why:
            raise argparse.ArgumentTypeError(f"{flag} = {text!r}: {why}")
        return path

    return parse


def _schemes(car=None) -> list:
    from savgs_drake.diagrams import schemes

    return schemes.names(car)


def _scheme_help(default_quarter="qa-savgs", default_full="f-savgs") -> str:
    """Every registered scheme by car, with the defaults (generated from the registry)."""
    def listed(car, default):
        return " | ".join(f"{n} (default)" if n == default else n for n in _schemes(car))

    return f"quarter: {listed('quarter', default_quarter)}; full: {listed('full', default_full)}"


def _add_long_run(parser):
    parser.add_argument("--long-run", action="store_true",
                        help="run even when the work is estimated over the 1 h limit "
                             "(savgs_drake/studies/work.py)")


def _add_no_cache(parser):
    parser.add_argument("--no-cache", action="store_true",
                        help="compute the design again instead of reading the design cache "
                             "(keyed by the content of the model files and the code)")


_angle = _ranged("--angle-deg", float, 0, 180)
_seed = _ranged("--seed", int, 0, 2**32 - 1, "[0, 2^32)")
_duration = _ranged("--duration", float, 0.5, 600)


SCHEME_COMMANDS = ("simulate", "linearise", "animate", "diagram", "sweep", "design", "robust")
"""The subcommands that take ``--scheme``: only they load the scheme registry to build their
choices and help (it imports pydrake and the syntheses, about 3 s), so ``--help``, ``road``,
``sdf`` and the other commands start at once."""


def _subcommand(argv) -> str | None:
    """The subcommand named in ``argv`` (its first word that is not an option), if any."""
    return next((a for a in argv if not a.startswith("-")), None)


def _parser(with_schemes: bool = True):
    """The command line; ``with_schemes=False``: the ``--scheme`` options without the registry's
    choices and lists (for a command that takes none)."""
    if with_schemes:
        names, listed = _schemes, _scheme_help
    else:
        def names(car=None):
            return None

        def listed(**defaults):
            return "a registered scheme"
    p = _Parser(prog="savgs-drake", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def corner_cmd(name, help_text):
        s = sub.add_parser(name, help=help_text)
        s.add_argument("--corner", choices=["front", "rear"], default="rear")
        s.add_argument("--angle-deg", type=_angle, default=90.0,
                       help="single-link angle Delta theta_SL in degrees, 0..180 (default 90)")
        s.add_argument("--json", action="store_true", help="print JSON")
        return s

    r = sub.add_parser("report", help="trim and linearisation report of both corners (main job)")
    r.add_argument("--out", type=_output_folder("--out"), default=Path("out/corners"),
                   help="output folder")
    r.add_argument("--angle-deg", type=_angle, default=90.0)
    r.add_argument("--json", action="store_true")
    corner_cmd("equivalent", "equivalent properties from the plant kinematics")
    corner_cmd("trim", "static equilibrium with the link held at an angle")
    q = corner_cmd("qecl", "the hand-derived equivalent quarter-car model (seed 3.1.9) of a corner")
    q.add_argument("--save", type=_output_file("--save", (".npz",)),
                   help="write A, B, C, D and the names to this .npz file")
    f = sub.add_parser("fecl", help="the hand-derived 19-state full-car equivalent model (seed "
                                    "3.1.10): parameters from the Drake plant, modes")
    f.add_argument("--angle-deg", type=_angle, default=90.0)
    f.add_argument("--save", type=_output_file("--save", (".npz",)),
                   help="write A, B, C, D and the names to this .npz file")
    f.add_argument("--json", action="store_true")
    lin = corner_cmd("linearise", "Drake linearisation reduced to a continuous LTI model, or "
                     "(--closed-loop) a whole scheme's nonlinear closed loop at its trim")
    lin.add_argument("--save", type=_output_file("--save", (".npz",)),
                     help="write A, B, C, D and names to this .npz file")
    lin.add_argument("--closed-loop", action="store_true",
                     help="linearise the closed loop of --car/--scheme (discrete, at the 90 deg "
                          "trim, flat road): n_states, stable, max_abs_eigenvalue, five least-"
                          "damped modes")
    lin.add_argument("--car", choices=["quarter", "full"], default="quarter")
    lin.add_argument("--scheme", help="with --closed-loop; " + listed())
    lin.add_argument("--damper-model", choices=["nonlinear", "linear"], default="nonlinear",
                     help="with --closed-loop: the plant's damper (nonlinear: the simulated one, "
                          "linearised at rest; linear: the calibrated c, road C's equivalent)")
    lin.add_argument("--margins", action="store_true",
                     help="with --closed-loop (an actuated scheme): loop_margins, each link-"
                          "reference loop's gain, phase, delay and disk margins")
    act = sub.add_parser("actuator", help="actuator + inner loop on the loaded corner: "
                         "bandwidth and a standard aggressive run")
    act.add_argument("--corner", choices=["front", "rear"], default="rear")
    act.add_argument("--profile", choices=["full_car", "chapter4"], default="full_car",
                     help="limits: full_car (+500/-1500 W, 0..160 deg) or chapter4 (+-1500 W, 0..180 deg)")
    act.add_argument("--seed", type=_seed, default=0, help="seed of the random-walk part")
    act.add_argument("--plot", type=_output_file("--plot", (".png", ".svg", ".pdf")),
                     help="write the torque-speed envelope plot here (.png, .svg or .pdf)")
    act.add_argument("--json", action="store_true")
    sim = sub.add_parser("simulate", help="simulate one scheme on one road and score it")
    sim.add_argument("--car", choices=["quarter", "full", "vehicle"], default="quarter",
                     help="quarter, full (the ride model) or vehicle (6-DOF body on Magic Formula "
                          "tyres, steered and driven by a virtual driver; the full car's schemes)")
    sim.add_argument("--scheme", choices=names(), default=None, help=listed())
    sim.add_argument("--road", default=None,
                     help="quarter: sine | bump | random (default) | force-sine | force-random; "
                          "full: ISO 8608 class A..H (default A) | bump-left")
    sim.add_argument("--manoeuvre", choices=["steady-cornering", "step-steer", "accel-brake",
                                             "brake-in-turn", "lane-change"], default=None,
                     help="full car, vehicle: a manoeuvre on the flat road instead of --road "
                          "(lane-change: ISO 3888-2, the vehicle only)")
    sim.add_argument("--lateral-acceleration-m-per-s2", type=_lateral_acceleration, default=None,
                     help="steady-cornering, step-steer: the target a_y, 0.5 <= |a_y| <= 10, "
                          "positive a left turn (default 5)")
    sim.add_argument("--seed", type=_seed, default=None,
                     help="random roads (quarter: random, force-random; full: ISO classes): the "
                          "road's seed (default 0)")
    sim.add_argument("--duration", type=_duration, default=None,
                     help="quarter car: simulated seconds, 0.5..600 (default per road; at least "
                          "what the road's metrics need)")
    sim.add_argument("--speed-kmh", type=_ranged("--speed-kmh", float, 1, 300), default=None,
                     help="full car on an ISO road (default 100); the vehicle's lane change: its "
                          "entry speed, 20..120 (default 50)")
    sim.add_argument("--length-m", type=_ranged("--length-m", float, 10, 1e5), default=None,
                     help="full car: ISO road length (default 1000; at least 1 s of road)")
    for parser in (sim, lin):
        parser.add_argument("--payload-kg", type=_ranged("--payload-kg", float, 0, 1000), default=0.0,
                            help="extra sprung mass at the sprung centre of mass, 0..1000 kg, the "
                                 "springs set for the nominal car, the designs the nominal car's "
                                 "(default 0)")
        parser.add_argument("--damper-scale", type=_ranged("--damper-scale", float, 0.5, 2.0),
                            default=1.0, help="x every damper coefficient, 0.5..2 (default 1)")
    sim.add_argument("--fault", type=_fault, action="append", default=None,
                     help="full car, SAVGS schemes: inject a fault, KIND:TARGET:TIME (repeatable): "
                          "link-jam:CORNER:T, power-loss:CORNER:T (CORNER front_left | front_right "
                          "| rear_left | rear_right), sensor-loss:SIGNAL:T (a measurement the "
                          "scheme reads, e.g. heave_acceleration_m_per_s2); reported with "
                          "fault_detected_s and the fall-back taken")
    sim.add_argument("--supervise", action="store_true",
                     help="full car, SAVGS schemes: build the fault supervisor without a fault "
                          "(it is always there with --fault)")
    sim.add_argument("--save", type=_output_file("--save", (".npz",)), default=None,
                     help="write every logged signal (port names, SI) with time_s to this .npz file")
    sim.add_argument("--json", action="store_true")
    _add_long_run(sim)
    for parser in (sim, lin):
        _add_no_cache(parser)
    rep = sub.add_parser("reproduce", help="reproduce a thesis chapter (report, metrics, figures)")
    rep.add_argument("chapter", choices=["chapter4", "chapter5", "chapter6", "chapter7", "robustness"],
                     help="a thesis chapter, or robustness: the mu analysis and the worst case "
                          "over payload 0..300 kg of the FE and mu designs (road A, 300 m)")
    rep.add_argument("--out", type=_output_folder("--out"), default=None,
                     help="output folder (default out/<chapter>, out/chapter7-vehicle)")
    rep.add_argument("--car", choices=["full", "vehicle"], default="full",
                     help="chapter7: today's car or the vehicle (6-DOF on Magic Formula tyres, its "
                          "manoeuvres beside today's car's)")
    rep.add_argument("--seeds", type=_seed, nargs="+", default=None,
                     help="random-road seeds (default 0 1 2; robustness: one seed, default 0)")
    rep.add_argument("--length-m", type=_ranged("--length-m", float, 10, 1e5), default=None,
                     help="chapters 5-7: ISO road length (default 1000); robustness: the worst "
                          "case's road A (default 300)")
    rep.add_argument("--workers", type=_ranged("--workers", int, 1, 256), default=None,
                     help="processes of the local dask cluster (default: one per core; 1 = serial)")
    rep.add_argument("--scheduler", default=None,
                     help="address of an existing dask scheduler (tcp://host:8786) instead")
    rep.add_argument("--no-robustness", action="store_true",
                     help="chapters 5-7: skip the payload / damper robustness table")
    rep.add_argument("--json", action="store_true")
    _add_long_run(rep)
    an = sub.add_parser("animate", help="run a case with Drake's MeshcatVisualizer recording and "
                        "write one HTML file that replays it offline in a browser")
    an.add_argument("--car", choices=["quarter", "full", "vehicle"], default="full",
                    help="vehicle: it drives the manoeuvre over the ground (path, cones, steer)")
    an.add_argument("--scheme", default=None, help=listed())
    an.add_argument("--road", default=None, help="as simulate (full default A, quarter random)")
    an.add_argument("--manoeuvre", choices=["steady-cornering", "step-steer", "accel-brake",
                                            "brake-in-turn", "lane-change"], default=None,
                    help="full car, vehicle: a manoeuvre on the flat road instead of --road "
                         "(lane-change: the vehicle only)")
    an.add_argument("--seed", type=_seed, default=None, help="random roads: the seed (default 0)")
    an.add_argument("--length-m", type=_ranged("--length-m", float, 10, 1e5), default=None,
                    help="full car, ISO roads: road length (default 200)")
    an.add_argument("--duration", type=_duration, default=None,
                    help="seconds to run and record (default: the whole case)")
    an.add_argument("--live", action="store_true",
                    help="also serve it on Meshcat's port while it runs, at real time")
    an.add_argument("--out", type=_output_file("--out", (".html",)), required=True,
                    help="the HTML file to write")
    _add_no_cache(an)
    _add_long_run(an)
    dg = sub.add_parser("diagram", help="the block diagram of a scheme: Drake's GetGraphvizString "
                        "as .dot, or drawn to .svg by Graphviz's dot")
    dg.add_argument("--car", choices=["quarter", "full"], default="full")
    dg.add_argument("--scheme", default=None, help=listed(default_full="fe-pid-savgs"))
    dg.add_argument("--max-depth", type=_ranged("--max-depth", int, 0, 10), default=1,
                    help="levels of nested diagrams drawn (default 1: the scheme's blocks, the "
                         "car as one)")
    dg.add_argument("--loggers", action="store_true", help="also draw the signal loggers")
    dg.add_argument("--out", type=_output_file("--out", (".dot", ".svg")), required=True,
                    help="FILE.dot or FILE.svg (.svg needs Graphviz's dot)")
    _add_no_cache(dg)
    sw = sub.add_parser("sweep", help="many full-car cases (schemes x speeds x seeds) on one ISO "
                        "road class: one row per case; a failed case is reported beside the others "
                        "(exit 1 once all have run)")
    sw.add_argument("--scheme", nargs="+", default=["f-savgs"], choices=names("full"),
                    help="one or more full-car schemes (default f-savgs): "
                         + " | ".join(names("full") or ["a registered scheme"]))
    sw.add_argument("--road", default="A", choices=list("ABCDEFGH"), help="ISO 8608 class (default A)")
    sw.add_argument("--seeds", type=_seed, nargs="+", default=None, help="road seeds (default 0)")
    sw.add_argument("--seed-count", type=_ranged("--seed-count", int, 1, 100000), default=None,
                    help="seeds 0 .. N-1 instead of --seeds")
    sw.add_argument("--speed-kmh", type=_ranged("--speed-kmh", float, 1, 300), nargs="+",
                    default=[100.0], help="one or more speeds (default 100)")
    sw.add_argument("--length-m", type=_ranged("--length-m", float, 10, 1e5), default=200.0,
                    help="road length per case (default 200)")
    sw.add_argument("--payload-kg", type=_ranged("--payload-kg", float, 0, 1000), default=0.0)
    sw.add_argument("--damper-scale", type=_ranged("--damper-scale", float, 0.5, 2.0), default=1.0)
    sw.add_argument("--workers", type=_ranged("--workers", int, 1, 256), default=None,
                    help="processes of the local dask cluster (default: one per core; 1 = serial)")
    sw.add_argument("--scheduler", default=None, help="address of an existing dask scheduler")
    sw.add_argument("--out", type=_output_file("--out", (".json",)), default=None,
                    help="write the rows to this .json file (once every case has run)")
    sw.add_argument("--json", action="store_true")
    _add_long_run(sw)
    road = sub.add_parser("road", help="write an ISO 8608 road profile (left and right tracks)")
    road.add_argument("--class", dest="road_class", choices=list("ABCDEFGH"), default="C")
    road.add_argument("--length-m", type=_ranged("--length-m", float, 1.0, 1e5), default=1000.0)
    road.add_argument("--seed", type=_seed, default=0)
    road.add_argument("--save", type=_output_file("--save", (".csv",)), required=True,
                      help="CSV file to write")
    cal = sub.add_parser("calibrate", help="re-solve the calibrated hardpoints E and G")
    cal.add_argument("--corner", choices=["front", "rear"], default="rear")
    cal.add_argument("--json", action="store_true")
    cd = sub.add_parser("calibrate-damper", help="calibrate the damper knees on the nonlinear "
                        "passive full car (Table 3.4 rule, ISO 8608 C by default) and score them")
    cd.add_argument("--class", dest="road_class", choices=list("ABCDEFGH"), default="C")
    cd.add_argument("--speed-kmh", type=_ranged("--speed-kmh", float, 1, 300), default=100.0)
    cd.add_argument("--length-m", type=_ranged("--length-m", float, 100, 1e5), default=1000.0)
    cd.add_argument("--seed", type=_seed, default=0)
    cd.add_argument("--check-only", action="store_true",
                    help="score the packaged knees on the road without calibrating (with "
                         "--road-equivalent: compare the stored equivalents with a new measurement)")
    cd.add_argument("--road-equivalent", action="store_true",
                    help="instead: measure each corner's road-equivalent damper coefficient (its "
                         "nonlinear passive quarter car on the chapter-4 random road, seed 1000, "
                         "60 s), the damper of the chapter-4 synthesis plants")
    cd.add_argument("--corner", action="append", default=None,
                    help="with --road-equivalent: front, rear or a corner YAML path (repeatable; "
                         "default front and rear)")
    cd.add_argument("--write", action="store_true",
                    help="with --road-equivalent: write the measured values into the corner YAML "
                         "files (damper.road_equivalent_Ns_per_m; the packaged files for front/rear)")
    cd.add_argument("--json", action="store_true")
    _add_design_parser(sub)
    _add_robust_parser(sub)
    sdf = sub.add_parser("sdf", help="print the rendered corner SDF")
    sdf.add_argument("--corner", choices=["front", "rear"], default="rear")
    return p


def _not_finite(data, key=""):
    """The key path (``a.b[2]``) of the first NaN or infinity in ``data``; None if every number
    is finite."""
    if isinstance(data, dict):
        children = ((f"{key}.{k}" if key else str(k), v) for k, v in data.items())
    elif isinstance(data, list | tuple):
        children = ((f"{key}[{i}]", v) for i, v in enumerate(data))
    else:
        return key if isinstance(data, float) and not math.isfinite(data) else None
    return next((bad for path, v in children if (bad := _not_finite(v, path))), None)


def _print(args, data, text):
    """Print ``data`` as JSON (``--json``) or ``text``; a number that is not finite is a failed
    run (RuntimeError naming it), never printed (JSON has no NaN)."""
    bad = _not_finite(data)
    if bad:
        raise RuntimeError(f"{bad} is not finite: the run did not produce that figure")
    if args.json:
        print(json.dumps(data, indent=2, allow_nan=False))
    else:
        print(text)


def _cmd_report(args):
    from savgs_drake.atomic import atomic_folder
    from savgs_drake.reporting.corners import write_report

    with atomic_folder(args.out) as tmp:
        out = write_report(tmp, args.angle_deg, progress=(lambda m: print(m, file=sys.stderr)))
    _print(args, out["summaries"], out["table"] + f"\n\nwritten to {args.out}/")


def _cmd_equivalent(args):
    from savgs_drake.analysis.kinematics import equivalent_properties
    from savgs_drake.params import load_corner
    from savgs_drake.systems.corner_plant import make_corner_plant

    _, handles = make_corner_plant(load_corner(args.corner))
    eq = equivalent_properties(handles, args.angle_deg).as_json()
    _print(args, eq, "\n".join(f"{k}: {v}" for k, v in eq.items() if "table" not in k))


def _cmd_trim(args):
    from savgs_drake.analysis.trim import trim

    res = trim(args.corner, args.angle_deg).as_json()
    _print(args, res, "\n".join(f"{k}: {v}" for k, v in res.items()))


def _cmd_linearise(args):
    if args.closed_loop:
        return _closed_loop(args)
    from savgs_drake.linear.corner import linearise

    if (args.scheme is not None or args.car != "quarter" or args.damper_model != "nonlinear"
            or args.payload_kg != 0.0 or args.damper_scale != 1.0 or args.no_cache
            or args.margins):
        raise ParameterError("--car, --scheme, --damper-model, --payload-kg, --damper-scale, "
                             "--margins and --no-cache apply only with --closed-loop")
    lin = linearise(args.corner, args.angle_deg)
    if args.save is not None:
        lin.save(args.save)
    data = lin.as_json()
    modes = "\n".join(f"  {m['frequency_hz']:.4g} Hz, zeta {m['damping_ratio']:.3f}"
                      for m in data["modes"])
    _print(args, data, f"{data['n_states']} states\ninputs {data['inputs']}\n"
                       f"outputs {data['outputs']}\nmodes:\n{modes}")


def _cmd_actuator(args):
    from savgs_drake.studies.inner_loop import actuator_report

    data = actuator_report(args.corner, args.profile, seed=args.seed, plot=args.plot)
    _print(args, data, "\n".join(f"{k}: {v}" for k, v in data.items()))


def _cmd_simulate(args):
    run, prepared = _simulate(args)
    if args.save is not None:
        from savgs_drake.atomic import save_signals

        save_signals(args.save, run.time_s, run.signals)
    m = {**run.metrics, "design_key": prepared.design_key, "design_source": prepared.design_source}
    _print(args, m, "\n".join(f"{k}: {v}" for k, v in m.items()))


def _cmd_reproduce(args):
    if args.car == "vehicle" and args.chapter != "chapter7":
        raise ParameterError(f"--car = 'vehicle' does not apply to {args.chapter}: only chapter7 "
                             "runs on the vehicle")
    if args.chapter == "robustness" and args.no_robustness:
        raise ParameterError("--no-robustness = True does not apply to robustness")
    if args.car == "vehicle" and not args.no_robustness:
        args.no_robustness = True  # the payload and damper rows are the full car's
    if args.chapter == "chapter4" and args.no_robustness:
        raise ParameterError("--no-robustness = True does not apply: chapter 4 has no "
                             "robustness table")
    _reproduce_defaults(args)
    args.out = args.out or Path("out") / (args.chapter + ("-vehicle" if args.car == "vehicle" else ""))
    from savgs_drake.studies.parallel import Runner

    _check_scheduler_flags(args)
    _check_reproduce_work(args)

    runner = Runner(workers=_workers(args), scheduler=args.scheduler,
                    progress_bar=sys.stderr.isatty(),
                    log=lambda msg: print(f"[{args.chapter}] {msg}", file=sys.stderr, flush=True))
    from savgs_drake.atomic import atomic_folder

    with atomic_folder(args.out) as tmp:
        data = _reproduce(args.chapter, tmp, args, runner)
    text = "\n".join(f"[{'x' if c['pass'] else ' '}] {c['check']}: {c['measured']}"
                     + ("" if c["pass"] else f" (missed: {c['reason'] or 'no recorded reason'})")
                     for c in data["checks"])
    _print(args, data["checks"], f"{text}\n\nwritten to {args.out}/report.md")


def _check_scheduler_flags(args):
    """``--scheduler``: not with ``--workers`` (the scheduler's workers run the cases), and a dask
    scheduler that answers (:func:`~savgs_drake.studies.parallel.check_scheduler`)."""
    if args.scheduler is None:
        return
    if args.workers is not None:
        raise ParameterError(f"--workers = {args.workers!r} with --scheduler: the scheduler's own "
                             "workers run the cases; give one of the two")
    from savgs_drake.studies.parallel import check_scheduler

    check_scheduler(args.scheduler, flag="--scheduler")


def _reproduce_defaults(args):
    """``--seeds`` and ``--length-m`` of ``reproduce``, each refused where the job has no use for
    it (chapter 4's durations are fixed; the robustness worst case runs on one seed) and
    otherwise the job's default when not given."""
    from savgs_drake.studies.robustness import ROBUSTNESS_LENGTH_M

    if args.chapter == "chapter4" and args.length_m is not None:
        raise ParameterError(f"--length-m = {args.length_m!r} does not apply: chapter 4's "
                             "quarter-car runs have fixed durations (chapters 5-7, robustness)")
    if args.chapter == "robustness":
        if args.seeds is not None and len(args.seeds) > 1:
            raise ParameterError(f"--seeds = {' '.join(map(str, args.seeds))}: the robustness "
                                 "worst case runs on one road; give one seed")
        args.seeds = args.seeds or [0]
        args.length_m = args.length_m or ROBUSTNESS_LENGTH_M
    args.seeds = args.seeds or [0, 1, 2]
    args.length_m = args.length_m or 1000.0


def _check_reproduce_work(args):
    """The chapters whose road length is a flag (5, 6, 7, the vehicle's 7): their ISO-road cases
    (roads A and C x seeds x the chapter's schemes) at the road's default speed, against the work
    limit (:func:`~savgs_drake.studies.work.check_work`); the bumps and manoeuvres are short."""
    if args.chapter == "chapter4":
        return  # fixed durations
    import importlib

    from savgs_drake.diagrams.full_car import FullCarRoadConfig

    road = FullCarRoadConfig(kind="A", length_m=args.length_m)
    if args.chapter == "robustness":  # the worst case: passive and each scheme at every point
        from savgs_drake.studies import worst_case as wc

        cases = len(wc.PAYLOADS_KG) * len(wc.DAMPERS) * (len(wc.SCHEMES) + 1)
    else:
        module = "chapter7_vehicle" if args.car == "vehicle" else args.chapter
        cases = 2 * len(args.seeds) * len(importlib.import_module(f"savgs_drake.studies.{module}").SCHEMES)
    check_work(f"{cases} road cases of --length-m = {args.length_m:g} at "
               f"{road.forward_speed_kmh:g} km/h", args.car, cases * road.duration_s,
               workers=_workers(args), long_run=args.long_run)


def _workers(args) -> int:
    """The processes that run a study's cases: ``--workers`` (default one per core), 1 as the
    estimate's share with a ``--scheduler`` (its workers are unknown here; Runner ignores it)."""
    from savgs_drake.studies.parallel import default_workers

    return 1 if args.scheduler else (args.workers or default_workers())


def _cmd_road(args):
    import numpy as np

    from savgs_drake.atomic import atomic_write_text
    from savgs_drake.systems.road_sources import iso8608_tracks

    x, left, right = iso8608_tracks(args.road_class, args.length_m, args.seed)
    rows = "\n".join(f"{a:.3f},{b:.6e},{c:.6e}" for a, b, c in zip(x, left, right, strict=True))
    atomic_write_text(args.save, "distance_m,left_height_m,right_height_m\n" + rows + "\n")
    print(f"ISO 8608 class {args.road_class}, {args.length_m:g} m, seed {args.seed}: "
          f"rms left {np.std(left) * 1e3:.2f} mm, right {np.std(right) * 1e3:.2f} mm -> {args.save}")


def _cmd_calibrate(args):
    from savgs_drake.analysis.calibration import calibrate
    from savgs_drake.params import load_corner

    res = calibrate(load_corner(args.corner))
    hp = res.params.hardpoints_m
    data = {"corner": args.corner, "E": hp.E, "G": hp.G,
            "damper_linear_Ns_per_m": res.params.damper.linear_Ns_per_m,
            "alpha_m_per_rad": res.alpha_m_per_rad, "k_eq_N_per_m": res.k_eq_N_per_m,
            "c_eq_Ns_per_m": res.c_eq_Ns_per_m, "installation_ratio": res.installation_ratio}
    _print(args, data, "\n".join(f"{k}: {v}" for k, v in data.items()))


def _cmd_sdf(args):
    from savgs_drake.params import load_corner
    from savgs_drake.systems.corner_plant import render_sdf

    print(render_sdf(load_corner(args.corner)))


def _reproduce(chapter, out, args, runner):
    """The chapter's study (``study_chapterN``, run by ``runner``) and its report written into
    the folder ``out`` (``write_chapterN``); returns what metrics.json holds."""
    seeds = tuple(args.seeds)
    if chapter == "robustness":
        from savgs_drake.reporting.worst_case import write_robustness
        from savgs_drake.studies.worst_case import study_robustness

        result = study_robustness(seeds=seeds, length_m=args.length_m,
                                  runner=runner)
        runner.log(f"figures and report into {args.out}")
        return write_robustness(out, result)
    if chapter == "chapter4":
        from savgs_drake.reporting.chapter4 import write_chapter4
        from savgs_drake.studies.chapter4 import study_chapter4

        result = study_chapter4(seeds=seeds, runner=runner)
        runner.log(f"figures and report into {args.out}")
        return write_chapter4(out, result)
    if args.car == "vehicle":
        from savgs_drake.reporting.chapter7_vehicle import write_chapter7_vehicle
        from savgs_drake.studies.chapter7_vehicle import study_chapter7_vehicle

        result = study_chapter7_vehicle(seeds=seeds, length_m=args.length_m, runner=runner)
        runner.log(f"report into {args.out}")
        return write_chapter7_vehicle(out, result)
    from savgs_drake.reporting import chapter5 as report5
    from savgs_drake.reporting import chapter6 as report6
    from savgs_drake.reporting import chapter7 as report7
    from savgs_drake.studies import chapter5, chapter6, chapter7

    study, write = {"chapter5": (chapter5.study_chapter5, report5.write_chapter5),
                    "chapter6": (chapter6.study_chapter6, report6.write_chapter6),
                    "chapter7": (chapter7.study_chapter7, report7.write_chapter7)}[chapter]
    result = study(seeds=seeds, length_m=args.length_m, runner=runner,
                   robustness=not args.no_robustness)
    runner.log(f"figures and report into {args.out}")
    return write(out, result)


def _road_equivalents(args):
    """``calibrate-damper --road-equivalent``: measure, compare with the stored value, write."""
    from savgs_drake.params import load_corner, models_dir
    from savgs_drake.studies import damper_calibration as dcal

    corners = args.corner or ["front", "rear"]
    if args.write and args.check_only:
        raise ParameterError("--write = True with --check-only: give one of the two")
    paths = {c: (models_dir() / f"corner_{c}.yaml" if c in ("front", "rear") else Path(c))
             for c in corners}
    stored = {c: load_corner(c).damper.road_equivalent_Ns_per_m for c in corners}  # refuses bad paths
    rows, lines = [], []
    for c in corners:
        measured = dcal.quarter_car_road_equivalent(c)
        change = measured / stored[c] - 1.0
        rows.append({"corner": c, "file": str(paths[c]), "stored_Ns_per_m": stored[c],
                     "measured_Ns_per_m": measured, "relative_change": change})
        lines.append(f"{c}: road_equivalent_Ns_per_m: {measured!r}   # stored {stored[c]!r} "
                     f"({change:+.2e}) in {paths[c]}")
    if args.write:
        for row in rows:
            dcal.write_road_equivalent(row["file"], row["measured_Ns_per_m"])
        lines.append("written")
    _print(args, {"road_equivalents": rows, "written": bool(args.write)}, "\n".join(lines))


def _calibrate_damper(args):
    from savgs_drake.studies import damper_calibration as dcal

    if args.road_equivalent:
        return _road_equivalents(args)
    if args.corner or args.write:
        raise ParameterError("--corner and --write apply only with --road-equivalent")

    road = dict(road_class=args.road_class, speed_kmh=args.speed_kmh, length_m=args.length_m,
                seed=args.seed)
    if args.check_only:
        check = dcal.check_damper(**road)
        data, lines = {"check": check.as_json()}, []
    else:
        cal = dcal.calibrate_damper(**road)
        check, data = cal.check, cal.as_json()
        lines = [f"{axle}: knee_speed_m_per_s: {knee:.4f}   # corner_{axle}.yaml"
                 for axle, knee in cal.knee_m_per_s.items()] + [f"passes: {len(cal.history) - 1}"]
    lines += [f"{c}: strut rate rms {check.strut_rate_rms_m_per_s[c]:.4f} m/s, equivalent "
              f"{check.equivalent_Ns_per_m[c]:.1f} Ns/m = {check.equivalent_ratio[c]:.4f} c"
              for c in check.equivalent_ratio]
    lines += [f"{name}: max |PSD error| 1-10 Hz {max(abs(e) for e in errs):.2f} dB"
              for name, errs in check.psd_error_db.items()]
    lines.append(f"targets (equivalent within {dcal.TOLERANCE_EQUIVALENT:.0%}, PSDs within "
                 f"{dcal.TOLERANCE_PSD_DB} dB): {'met' if check.met else 'NOT met'}")
    _print(args, data, "\n".join(lines))


def _add_robust_parser(sub):
    r = sub.add_parser("robust", help="structured singular value (mu) analysis of a scheme's design: "
                       "robust stability and performance over payload, dampers, tyres and the "
                       "actuators' lag and delay (uncertainty.yaml)")
    r.add_argument("--car", choices=["quarter", "full"], default="full")
    r.add_argument("--scheme", default=None,
                   help="a scheme with a mu analysis (default fe-savgs for the full car, qa-savgs "
                        "for the quarter car)")
    r.add_argument("--corner", choices=["front", "rear"], default="rear",
                   help="the quarter car's corner (default rear)")
    r.add_argument("--payload-range", nargs=2, type=float, metavar=("KG", "KG"), default=None,
                   help="payload added at the sprung centre of mass, kg (default 0 .. 20 %% of the "
                        "sprung mass)")
    r.add_argument("--damper-range", nargs=2, type=float, metavar=("A", "B"), default=None,
                   help="x each damper's coefficient (default 0.8 1.2)")
    r.add_argument("--frequencies", type=_ranged("--frequencies", int, 8, 2000), default=80,
                   help="points of the log frequency grid 0.05-200 Hz (default 80)")
    r.add_argument("--save", type=_output_file("--save", (".npz",)),
                   help="write the mu curves against frequency to this .npz file")
    _add_no_cache(r)
    r.add_argument("--json", action="store_true")


def _robust(args):
    """Bad input (a scheme without a mu analysis, a range out of bounds) is one line on stderr and
    exit status 2, before any work; the curves are written only after the whole analysis."""
    from savgs_drake.analysis.robust import frequency_grid
    from savgs_drake.atomic import atomic_save_npz
    from savgs_drake.studies.robust import check_ranges, robust_analysis, robust_scheme

    name = robust_scheme(args.scheme, args.car).name
    check_ranges(args.payload_range, args.damper_range)
    if args.car == "full" and args.corner != "rear":
        raise ParameterError(f"--corner = {args.corner!r} applies only with --car quarter")
    res = robust_analysis(name, args.car, corner=args.corner, payload_range_kg=args.payload_range,
                          damper_range=args.damper_range, frequencies_hz=frequency_grid(args.frequencies),
                          use_cache=not args.no_cache)
    data = res.as_json()
    if args.save is not None:
        atomic_save_npz(args.save, **res.curves())
        data["saved"] = str(args.save)
    wc = (f"{data['worst_case_performance']:.3f}" if data["worst_case_payload_stable"]
          else "unstable")
    text = (f"{name} ({args.car} car): mu_RS peak {data['mu_rs_peak']:.3f} at "
            f"{data['mu_rs_peak_frequency_hz']:.3g} Hz (lower bound {data['mu_rs_lower_peak']:.3f}; "
            f"all blocks complex {data['mu_rs_complex_peak']:.3f}): "
            f"{'robustly stable' if data['robustly_stable'] else 'NOT proven robustly stable'}\n"
            f"mu_RP peak {data['mu_rp_peak']:.3f} at {data['mu_rp_peak_frequency_hz']:.3g} Hz "
            f"(nominal performance {data['nominal_performance']:.3f} of gamma): robust performance "
            f"{'met' if data['robust_performance'] else 'not met'}\n"
            f"worst-case payload {data['worst_case_payload_kg']:.1f} kg in "
            f"{data['payload_range_kg'][0]:g}..{data['payload_range_kg'][1]:g} kg "
            f"(weighted norm {wc} of gamma)")
    _print(args, data, text)


def _add_design_parser(sub):
    d = sub.add_parser("design", help="verified H-infinity synthesis (each gamma of the bisection "
                       "checked on the closed loop); optionally save the plant and controller")
    d.add_argument("--car", choices=["quarter", "full"], default="quarter")
    d.add_argument("--plant", choices=["ours", "thesis-qcl"], default="ours",
                   help="ours: our Drake linearisation (rear corner, or the FCL); thesis-qcl: the "
                        "QCL printed in seed 4.3.1, read in cm (--car quarter only)")
    d.add_argument("--weights", choices=["retuned", "thesis"], default="retuned",
                   help="quarter car: hinf_quarter_car.yaml (retuned) or the seed 4.3.3 set; "
                        "full car: both name hinf_full_car.yaml, the seed 5.3.2 set")
    d.add_argument("--save", type=_output_file("--save", (".npz",)),
                   help="write the generalised plant P_A..P_D, the controller "
                   "K_A..K_D, n_measurements and n_controls to this .npz file")
    d.add_argument("--scheme", default=None,
                   help="our plant, retuned weights: the design of this scheme (default qa-savgs "
                        "for the quarter car, f-savgs for the full car; fe-savgs too)")
    _add_no_cache(d)
    d.add_argument("--json", action="store_true")


def _design(args):
    """Bad input (a plant the car does not allow; the output file is checked by the parser) is
    one line on stderr and exit status 2, before any work. Our plant with the retuned weights is
    the scheme's own design (``--scheme``, default qa-savgs / f-savgs), the one ``simulate``
    uses, through the design cache (the same ``design_key``)."""
    from savgs_drake.synthesis.design import PLANTS, DesignRun, synthesise

    if args.plant not in PLANTS[args.car]:
        raise ParameterError(f"--plant = {args.plant!r} is not allowed with --car {args.car}; "
                             f"allowed: {', '.join(PLANTS[args.car])}")
    ours = (args.plant, args.weights) == ("ours", "retuned")
    if args.scheme and not ours:
        raise ParameterError(f"--scheme = {args.scheme!r} designs on our plant with its own weights "
                             "(--plant ours --weights retuned)")
    if ours:
        from savgs_drake.diagrams import schemes
        from savgs_drake.params import FuzzyBlend
        from savgs_drake.studies.designs import scheme_design
        from savgs_drake.synthesis.h2_design import H2Design
        from savgs_drake.synthesis.h2_full_car import FullCarH2Design
        from savgs_drake.synthesis.hinf import HinfDesign
        from savgs_drake.synthesis.hinf_full_car import FullCarDesign
        from savgs_drake.synthesis.mpc_design import MpcDesign
        from savgs_drake.synthesis.recipes import FeSavgsDesign

        scheme = schemes.get(_checked_scheme(args), args.car)
        if scheme.design_type in (H2Design, FullCarH2Design):
            return _h2_design(args, scheme)
        if scheme.design_type is MpcDesign:
            return _mpc_design(args, scheme)
        if scheme.design_type is FuzzyBlend:
            return _fuzzy_design(args, scheme)
        one_synthesis = (HinfDesign, FullCarDesign, FeSavgsDesign)
        if not (isinstance(scheme.design_type, type) and issubclass(scheme.design_type, one_synthesis)):
            raise ParameterError(f"--scheme = {scheme.name!r}: its design is not one H-infinity "
                                 "or H2 synthesis (give qa-savgs, h2-savgs, f-savgs or fe-savgs)")
        got = scheme_design(scheme.name, args.car, use_cache=not args.no_cache)
        run = DesignRun(args.car, args.plant, args.weights, scheme.weights_file,
                        getattr(got.design, "hinf", got.design), float(round(got.seconds, 3)),
                        got.key, got.source, scheme.name)
    else:
        run = synthesise(args.car, args.plant, args.weights)
    if args.save is not None:
        run.save(args.save)
    data = run.as_json()
    which = (f"scheme {run.scheme}'s design {run.design_key} ({run.design_source})" if run.scheme
             else "not a scheme's design (computed, not cached)")
    _print(args, data, f"{args.car} car, plant {args.plant}, weights {run.weights_file}: gamma_opt "
                       f"{data['gamma_opt']:.5g}, gamma {data['gamma']:.5g}, closed-loop norm "
                       f"{data['closed_loop_norm']:.5g} "
                       f"({'verified' if data['verified'] else 'NOT verified'}), controller order "
                       f"{data['order']}, {data['synthesis_time_s']:.2f} s; {which}"
                       + (f"\nwritten to {args.save}" if args.save is not None else ""))


def _scheme_design_data(args, scheme):
    """The scheme's design through the cache and what ``design`` prints of it: (the
    :class:`~savgs_drake.synthesis.cache.CachedDesign`, its JSON with the car, scheme, weights
    file, synthesis time and cache key)."""
    from savgs_drake.studies.designs import scheme_design

    got = scheme_design(scheme.name, args.car, use_cache=not args.no_cache)
    return got, {"car": args.car, "scheme": scheme.name, "weights_file": scheme.weights_file,
                 **got.design.as_json(), "synthesis_time_s": float(round(got.seconds, 3)),
                 "design_key": got.key, "design_source": got.source}


def _h2_design(args, scheme):
    """``design --scheme h2-savgs`` (or ``f-h2-savgs``): the H2 design's norm, order and
    verification; ``--save`` writes its controller K_A..K_D."""
    from savgs_drake.atomic import atomic_save_npz

    got, data = _scheme_design_data(args, scheme)
    d = got.design
    if args.save is not None:
        atomic_save_npz(args.save, K_A=d.K.A, K_B=d.K.B, K_C=d.K.C, K_D=d.K.D,
                        n_measurements=d.n_measurements, n_controls=d.n_controls,
                        h2_norm=d.h2_norm)
    linear = ("" if "linear_rci_improvement_pct" not in data else
              f"; on the synthesis plant RCI {data['linear_rci_improvement_pct']:.1f} %, RHI "
              f"{data['linear_rhi_improvement_pct']:.1f} % at "
              f"{data['linear_link_rate_rms_rad_per_s']:.2f} rad/s rms")
    _print(args, data, f"{args.car} car, {scheme.name} ({scheme.weights_file}): H2 norm "
                       f"{data['h2_norm']:.5g} ({'verified' if data['verified'] else 'NOT verified'}), "
                       f"controller order {data['order']}{linear}; design {got.key} ({got.source})"
                       + (f"\nwritten to {args.save}" if args.save is not None else ""))


def _mpc_design(args, scheme):
    """``design --scheme mpc-savgs``: the MPC's model order, horizon, QP size and verification
    (its unconstrained law is H2-SAVGS's, whose H2 norm it prints); ``--save`` writes the law,
    the estimator and the QP's matrices."""
    from savgs_drake.atomic import atomic_save_npz

    got, data = _scheme_design_data(args, scheme)
    d = got.design
    if args.save is not None:
        atomic_save_npz(args.save, Az=d.Az, Bc=d.Bc, By=d.By, F=d.F, H=d.H,
                        angle_rows=d.angle_rows, angle_free=d.angle_free,
                        command_rows=d.command_rows, command_free=d.command_free)
    _print(args, data, f"{args.car} car, {scheme.name} ({scheme.weights_file}): model order "
                       f"{data['order']}, horizon {data['horizon_blocks']} x "
                       f"{1e3 * data['horizon_s'] / data['horizon_blocks']:g} ms, QP "
                       f"{data['qp_variables']} variables x {data['qp_constraint_rows']} rows "
                       f"({data['solver']}); "
                       f"unconstrained: H2-SAVGS (H2 norm {data['h2_norm_unconstrained']:.5g}), "
                       f"sampled loop {'stable (verified)' if data['verified'] else 'NOT stable'}"
                       f"; design {got.key} ({got.source})"
                       + (f"\nwritten to {args.save}" if args.save is not None else ""))


def _fuzzy_design(args, scheme):
    """``design --scheme fuzzy-savgs``: nothing is synthesised; the rules' data and the
    controller's order (body speed, filtered deflection, link reference)."""
    import dataclasses as dc

    if args.save is not None:
        raise ParameterError(f"--save = {str(args.save)!r}: {scheme.name} has no synthesised "
                             f"controller to save (its rules are {scheme.weights_file})")
    from savgs_drake.studies.designs import scheme_design

    got = scheme_design(scheme.name, args.car, use_cache=not args.no_cache)
    data = {"car": args.car, "scheme": scheme.name, "weights_file": scheme.weights_file,
            "synthesised": False, "order": 3, **dc.asdict(got.design)}
    _print(args, data, f"{args.car} car, {scheme.name} ({scheme.weights_file}): no synthesis (a "
                       f"Sugeno blend, skyhook {data['skyhook_gain_rad_per_m']:g} / groundhook "
                       f"{data['groundhook_gain_rad_per_m']:g} rad/s per m/s), controller order 3; "
                       "its loop's stability: linearise --closed-loop")


def _equivalent_model(args):
    from savgs_drake.linear.fecl import fecl, fecl_parameters
    from savgs_drake.linear.qecl import corner_qecl

    model = (corner_qecl(args.corner, args.angle_deg) if args.command == "qecl"
             else fecl(fecl_parameters(args.angle_deg)))
    if args.save is not None:
        model.save(args.save)
    data = model.as_json()
    params = data["parameters"]
    modes = "\n".join(f"  {m['frequency_hz']:.4g} Hz, zeta {m['damping_ratio']:.4f}"
                      for m in data["modes"])
    _print(args, data, "\n".join(f"{k}: {v:.6g}" for k, v in params.items())
           + f"\nmodes:\n{modes}" + (f"\nwritten to {args.save}" if args.save else ""))


def _closed_loop(args):
    from savgs_drake.diagrams import schemes
    from savgs_drake.studies.closed_loop import closed_loop, loop_margins, open_loop

    scheme = _checked_scheme(args)
    if args.save is not None or args.corner != "rear" or args.angle_deg != 90.0:
        raise ParameterError("--save, --corner and --angle-deg do not apply with --closed-loop "
                             "(the closed loop is linearised at its 90 deg trim)")
    if args.margins and not schemes.get(scheme).actuated:
        raise ParameterError(f"--margins: --scheme = {scheme!r} drives no links, so it has no "
                             "link-reference loop; allowed: an actuated scheme")
    variation = {"damper_model": args.damper_model, "payload_kg": args.payload_kg,
                 "damper_scale": args.damper_scale, "use_cache": not args.no_cache}
    data = closed_loop(args.car, scheme, **variation).as_json()
    text = ""
    if args.margins:
        from savgs_drake.systems.full_car_plant import CORNERS

        corners = ["corner"] if args.car == "quarter" else list(CORNERS)
        margins = loop_margins(open_loop(args.car, scheme, **variation), corners)
        data["loop_margins"] = [m.as_json() for m in margins]
        text = "\nloop margins (loop at a time; 'all': every loop at once):\n" + "\n".join(
            f"  {m.describe()}" for m in margins)
    modes = "\n".join(f"  {m['frequency_hz']:.4g} Hz, zeta {m['damping_ratio']:.4f}"
                      for m in data["modes"])
    _print(args, data, f"{args.car} car, {scheme}, closed loop: {data['n_states']} states, "
                       f"{'stable' if data['stable'] else 'UNSTABLE'} (max |z| "
                       f"{data['max_abs_eigenvalue']:.6f}); least-damped modes:\n{modes}{text}")


def _case_seconds(cfg) -> float:
    """Simulated seconds of a full-car or vehicle config's case."""
    return cfg.manoeuvre_profile().duration_s if cfg.manoeuvre else cfg.road.duration_s


def _road_flags(cfg) -> str:
    if cfg.manoeuvre:
        return f"--manoeuvre {cfg.manoeuvre}"
    return f"--length-m = {cfg.road.length_m:g} at --speed-kmh = {cfg.road.forward_speed_kmh:g}"


def _refuse_flags(args, flags, why):
    """ParameterError naming the first of ``flags`` (attribute names) that was given."""
    for name in flags:
        value = getattr(args, name)
        if value is not None:
            flag = "--" + name.replace("_", "-")
            raise ParameterError(f"{flag} = {value!r} does not apply: {why}")


def _checked_scheme(args, full_default="f-savgs"):
    """``--scheme``, or the car's default (quarter: qa-savgs; full: ``full_default``), checked
    against ``--car`` in the registry."""
    from savgs_drake.diagrams import schemes

    scheme = args.scheme or ("qa-savgs" if args.car == "quarter" else full_default)
    allowed = schemes.names("full" if args.car == "vehicle" else args.car)
    if scheme not in allowed:
        raise ParameterError(f"--scheme = {scheme!r} is not one of {allowed} for --car {args.car}")
    return scheme


def _scheme_and_road(args):
    """``simulate``'s and ``animate``'s scheme and road (the car's defaults: the random road, road
    A; a manoeuvre drives the car on the flat road, the lane change only the vehicle), each
    checked against ``--car``."""
    from savgs_drake.diagrams.full_car import FULL_ROADS
    from savgs_drake.diagrams.quarter_car import ROADS

    if args.car == "quarter":
        if args.manoeuvre:
            raise ParameterError(f"--manoeuvre = {args.manoeuvre!r} applies only to --car full")
        road, roads = args.road or "random", ROADS
    else:
        if args.manoeuvre and args.road is not None:
            raise ParameterError(f"--road = {args.road!r} with --manoeuvre = {args.manoeuvre!r}: "
                                 "manoeuvres run on the flat road (give one of the two)")
        if args.car == "full" and args.manoeuvre == "lane-change":
            raise ParameterError("--manoeuvre = 'lane-change' needs a car that steers: --car vehicle")
        road, roads = "flat" if args.manoeuvre else (args.road or "A"), FULL_ROADS
    scheme = _checked_scheme(args)
    if road not in roads:
        raise ParameterError(f"--road = {road!r} is not one of {list(roads)} for --car {args.car}")
    return scheme, road


def _animate(args):
    from savgs_drake.studies.animation import animate

    scheme, road = _scheme_and_road(args)
    if args.car == "quarter":
        from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig
        from savgs_drake.studies.designs import prepare_quarter_car

        _refuse_flags(args, ("length_m",), "the quarter car's record is --duration")
        rc = RoadConfig(kind=road, seed=args.seed or 0)
        if args.duration is not None:
            rc.duration_s = args.duration
        cfg = QuarterCarConfig(scheme=scheme, road=rc)
        prepared = prepare_quarter_car(cfg, use_cache=not args.no_cache)
    else:
        from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
        from savgs_drake.diagrams.vehicle import VehicleConfig
        from savgs_drake.studies.designs import prepare_full_car, prepare_vehicle

        config_class, prepare = (VehicleConfig, prepare_vehicle) if args.car == "vehicle" else (
            FullCarConfig, prepare_full_car)
        cfg = config_class(scheme=scheme, road=FullCarRoadConfig(
            kind=road, seed=args.seed or 0, length_m=args.length_m or 200.0),
            manoeuvre=args.manoeuvre or "")
        cfg.validate()
        case_s = _case_seconds(cfg)
        check_work(_road_flags(cfg), args.car, min(case_s, args.duration or case_s),
                   long_run=args.long_run)
        if args.duration is not None and args.duration > case_s:
            raise ParameterError(
                f"--duration = {args.duration!r} is longer than the case ({case_s:g} s: "
                f"{_road_flags(cfg)}); give at most {case_s:g}"
                + ("" if cfg.manoeuvre else " or a longer road"))
        prepared = prepare(cfg, use_cache=not args.no_cache)
    out = animate(cfg, args.out, prepared, duration_s=args.duration, live=args.live)
    print(f"{args.car} car, {scheme}: {out['frames']} frames over {out['duration_s']:g} s "
          f"written to {out['out']}" + (f" (live at {out['live_url']})" if args.live else ""))


def _diagram(args):
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
    from savgs_drake.diagrams.quarter_car import QuarterCarConfig, RoadConfig
    from savgs_drake.reporting.diagram_picture import check_can_draw, write_diagram_picture

    scheme = _checked_scheme(args, full_default="fe-pid-savgs")
    check_can_draw(args.out)
    if args.car == "full":
        from savgs_drake.diagrams.full_car import make_full_car_diagram
        from savgs_drake.studies.designs import prepare_full_car

        cfg = FullCarConfig(scheme=scheme, road=FullCarRoadConfig(kind="flat"))
        prepare, make = prepare_full_car, make_full_car_diagram
    else:
        from savgs_drake.diagrams.quarter_car import make_quarter_car_diagram
        from savgs_drake.studies.designs import prepare_quarter_car

        cfg = QuarterCarConfig(scheme=scheme, road=RoadConfig(kind="flat", duration_s=1.0))
        prepare, make = prepare_quarter_car, make_quarter_car_diagram
    diagram, _ = make(cfg, prepare(cfg, use_cache=not args.no_cache))
    write_diagram_picture(diagram, args.out, max_depth=args.max_depth, loggers=args.loggers)
    print(f"{args.car} car, {scheme}: {args.out}")


def _sweep(args):
    from savgs_drake.studies.parallel import Runner
    from savgs_drake.studies.sweep import sweep, sweep_configs

    if args.seeds is not None and args.seed_count is not None:
        raise ParameterError(f"--seed-count = {args.seed_count!r} with --seeds: give one of the two")
    seeds = list(range(args.seed_count)) if args.seed_count else (args.seeds or [0])
    configs = sweep_configs(args.scheme, args.road, seeds, args.speed_kmh, args.length_m,
                            payload_kg=args.payload_kg, damper_scale=args.damper_scale)
    _check_scheduler_flags(args)
    workers = _workers(args)
    check_work(f"{len(configs)} cases of --length-m = {args.length_m:g}", "full",
               sum(c.road.duration_s for c in configs), workers=workers, long_run=args.long_run)
    rows = sweep(configs, runner=Runner(workers=workers, scheduler=args.scheduler,
                                        progress_bar=sys.stderr.isatty()))
    failed = [r for r in rows if not r["ok"]]
    if args.out is not None:
        from savgs_drake.atomic import atomic_write_text

        atomic_write_text(args.out, json.dumps({"rows": rows, "failed": len(failed)}, indent=2,
                                               allow_nan=False) + "\n")
    text = "\n".join(
        f"{r['scheme']} {r['road']} seed {r['seed']} {r['speed_kmh']:g} km/h: " + (
            f"heave {r['rms_heave_acceleration_m_per_s2']:.4f}, pitch "
            f"{r['rms_pitch_acceleration_rad_per_s2']:.4f}, roll "
            f"{r['rms_roll_acceleration_rad_per_s2']:.4f}"
            + (", LIMITS BROKEN" if r["limits_violated"] else "") if r["ok"] else f"FAILED: {r['error']}")
        for r in rows)
    _print(args, rows, text)
    if failed:
        raise RuntimeError(f"{len(failed)} of {len(rows)} cases failed (their rows say why); "
                           "every case ran to the end")


def _simulate(args):
    if args.car in ("full", "vehicle"):
        _refuse_flags(args, ("duration",), "the full car's record is --length-m / --speed-kmh (ISO "
                      "roads) or the manoeuvre's own")
    scheme, road = _scheme_and_road(args)
    if args.car == "quarter":
        _refuse_flags(args, ("speed_kmh", "length_m", "lateral_acceleration_m_per_s2"),
                      "the quarter car's record is --duration")
        if road not in ("random", "force-random"):
            _refuse_flags(args, ("seed",), f"--road {road} is not random")
        if args.fault:
            raise ParameterError(f"--fault = {str(args.fault[0])!r} does not apply: faults are "
                                 "injected into the full car (--car full)")
        if args.supervise:
            raise ParameterError("--supervise = True applies only to --car full")
        from savgs_drake.studies.designs import prepare_quarter_car
        from savgs_drake.studies.quarter_car import case_config, simulate_quarter_car

        cfg = case_config(scheme, road, seed=args.seed or 0, duration_s=args.duration,
                          damper_scale=args.damper_scale, payload_kg=args.payload_kg,
                          check_scored=True)
        check_work(f"--duration = {cfg.road.duration_s:g}", "quarter", cfg.road.duration_s,
                   long_run=args.long_run)
        prepared = prepare_quarter_car(cfg, use_cache=not args.no_cache)
        return simulate_quarter_car(cfg, prepared), prepared
    lane_change_speed = None
    if args.manoeuvre == "lane-change" and args.speed_kmh is not None:
        # The lane change's entry speed (ISO 3888-2's result is the highest one passed).
        lane_change_speed, args.speed_kmh = args.speed_kmh, None
        if not 20.0 <= lane_change_speed <= 120.0:
            raise ParameterError(f"--speed-kmh = {lane_change_speed!r} is outside the lane "
                                 "change's allowed range 20..120")
    if road not in tuple("ABCDEFGH"):
        _refuse_flags(args, ("seed", "speed_kmh", "length_m"),
                      f"{args.manoeuvre or road} is not an ISO road" + (
                          " (the bump is crossed at 20 km/h)" if road == "bump-left" else ""))
    if args.manoeuvre not in ("steady-cornering", "step-steer"):
        _refuse_flags(args, ("lateral_acceleration_m_per_s2",),
                      "it sets the target of --manoeuvre steady-cornering or step-steer")
    from savgs_drake.diagrams.full_car import FullCarConfig, FullCarRoadConfig
    from savgs_drake.studies.designs import prepare_full_car
    from savgs_drake.studies.full_car import simulate_full_car

    config_class, prepare, simulate = FullCarConfig, prepare_full_car, simulate_full_car
    if args.car == "vehicle":
        from savgs_drake.diagrams.vehicle import VehicleConfig
        from savgs_drake.studies.designs import prepare_vehicle
        from savgs_drake.studies.vehicle import simulate_vehicle

        config_class, prepare, simulate = VehicleConfig, prepare_vehicle, simulate_vehicle
    road_cfg = FullCarRoadConfig(kind=road, seed=args.seed or 0)
    if args.speed_kmh is not None:
        road_cfg.speed_kmh = args.speed_kmh
    if args.length_m is not None:
        road_cfg.length_m = args.length_m
    cfg = config_class(scheme=scheme, road=road_cfg, manoeuvre=args.manoeuvre or "",
                       payload_kg=args.payload_kg, damper_scale=args.damper_scale,
                       faults=tuple(args.fault or ()), supervise=args.supervise)
    from savgs_drake.diagrams import schemes

    if args.supervise and not schemes.get(scheme, "full").actuated:
        raise ParameterError(f"--supervise = True does not apply: {scheme} drives no actuators")
    if args.lateral_acceleration_m_per_s2 is not None:
        cfg.lateral_acceleration_m_per_s2 = args.lateral_acceleration_m_per_s2
    if lane_change_speed is not None:
        cfg.lane_change_speed_kmh = lane_change_speed
    cfg.validate()
    cfg.road.check_scored()
    check_work(_road_flags(cfg), args.car, _case_seconds(cfg), long_run=args.long_run)
    prepared = prepare(cfg, use_cache=not args.no_cache)
    return simulate(cfg, prepared), prepared


_COMMANDS = {
    "report": _cmd_report,
    "equivalent": _cmd_equivalent,
    "trim": _cmd_trim,
    "linearise": _cmd_linearise,
    "actuator": _cmd_actuator,
    "simulate": _cmd_simulate,
    "sweep": _sweep,
    "diagram": _diagram,
    "animate": _animate,
    "reproduce": _cmd_reproduce,
    "road": _cmd_road,
    "calibrate": _cmd_calibrate,
    "calibrate-damper": _calibrate_damper,
    "design": _design,
    "robust": _robust,
    "qecl": _equivalent_model,
    "fecl": _equivalent_model,
    "sdf": _cmd_sdf,
}
"""Each subcommand's handler (``args`` from :func:`_parser`)."""


PROGRESS_COMMANDS = ("simulate", "animate", "robust")
"""The one-run subcommands that show their progress bar on a terminal (the simulation's, the mu
analysis's frequencies; the studies show a bar of their cases instead)."""


def _run(args):
    from savgs_drake.progress import shown

    with shown(args.command in PROGRESS_COMMANDS and sys.stderr.isatty()):
        _COMMANDS[args.command](args)


def _closed_stdout() -> str | None:
    """Why nothing printed would reach anyone (None if standard output is open): started with it
    closed (``>&-``), Python leaves ``sys.stdout`` None and print() drops every line."""
    if sys.stdout is None:
        return "standard output is closed (started with >&-?): the results would be lost"
    try:
        os.fstat(sys.stdout.fileno())
    except (AttributeError, io.UnsupportedOperation):
        pass  # an in-memory stream (a test's capture): open
    except (OSError, ValueError):  # a bad descriptor, or a closed file object
        return "standard output is closed: the results would be lost"
    return None


def main(argv=None):
    """The command line (module docstring): exit status 0, 1 (a failed run), 2 (bad input,
    before any work) or 130 (Ctrl-C or SIGTERM, from the first instruction on)."""
    import signal

    # First, while the parser imports the scheme registry (pydrake, ~2 s) and nothing is written
    # yet: Ctrl-C or SIGTERM exits at once with one line (an exception raised inside a C
    # extension's import would surface as ImportError and a traceback). Then, for the work:
    # SIGTERM unwinds like Ctrl-C, so temporary files and folders are removed on the way out.
    def _at_start(signum, frame):
        os.write(2, b"savgs-drake: interrupted\n")
        os._exit(130)

    with contextlib.suppress(ValueError):  # only the main thread may set them
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, _at_start)
    command = "savgs-drake"
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        # Files only: the CLI never opens a window, whatever MPLBACKEND says (a bad value would
        # otherwise break the first import of matplotlib, which only plotting commands do).
        os.environ["MPLBACKEND"] = "Agg"
        if "matplotlib" in sys.modules:
            sys.modules["matplotlib"].use("Agg")
        args = _parser(with_schemes=_subcommand(argv) in SCHEME_COMMANDS).parse_args(argv)
        command = f"savgs-drake {args.command}"
        why = _closed_stdout()
        if why:
            raise ParameterError(why)
        _unwinding_signals()
        _run(args)
        sys.stdout.flush()
    except ParameterError as err:  # bad input: the parameter, its value, what is allowed
        print(f"{command}: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader (| head) went away: say so once, write nothing more
        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print(f"{command}: error: standard output was closed by its reader; output lost",
              file=sys.stderr)
        return 1
    except (ValueError, RuntimeError, OSError) as err:  # detected failure of the run itself
        print(f"{command}: error: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return 130
    finally:
        _unwinding_signals()  # argparse's own exit included
    return 0


def _unwinding_signals():
    """Ctrl-C and SIGTERM raise KeyboardInterrupt (the work's temporaries are removed)."""
    import signal

    with contextlib.suppress(ValueError):  # only the main thread may set them
        signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, signal.default_int_handler)


if __name__ == "__main__":
    sys.exit(main())
