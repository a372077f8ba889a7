"""`auv-cosim report OUTDIR`: every thesis comparison, regenerated through the FMUs.

Chapter 3 (the controller studies), chapter 4 (the fields) and chapter 5 (the
docking mission) are written into OUTDIR with a Markdown summary that puts
our numbers beside the thesis's. The runs are the campaigns of
examples/campaigns/, executed by the campaign runner, so a rerun reuses every
case already finished.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from auv_cosim.orchestrator.campaign import CampaignResult, load_campaign, run_campaign
from auv_cosim.orchestrator.errors import UserError



def register(sub: Any, common: argparse.ArgumentParser) -> None:
    report = sub.add_parser("report", parents=[common], help="regenerate every thesis comparison into one folder",
                            description="Run the shipped campaigns (examples/campaigns/) through our FMUs, built "
                                        "from the installed sources on first need, and write the chapter 3 "
                                        "controller study, the chapter 4 fields and the chapter 5 docking results "
                                        "as PNG figures, with summary.md beside the thesis's numbers. The inputs "
                                        "are copied to OUTDIR/inputs; finished cases are reused on a rerun.")
    report.add_argument("out", type=Path, metavar="OUTDIR", help="folder for the report")
    report.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: one per core)")
    report.add_argument("--runs", type=Path, metavar="DIR",
                        help="where the campaigns' per-case results go (default: OUTDIR/campaigns)")
    report.add_argument("--json", action="store_true", help="print the summary's path as one JSON document")
    report.set_defaults(handler=_report)


# chapter 3's three, then chapter 5's: the matrix on the thesis's geometry, the matrix on our default nodes,
# the currents, the laws, the matrix on wide nodes, figs. 5.5/5.6 through the FMUs, the profiles' variants,
# then the optional parts of chapters 4-5 (eqs. 4.9, 5.17, 5.7-5.8, Definition 4.1)
CAMPAIGNS = ("controller_study", "controller_switching", "coefficient_study", "thesis_matrix", "docking_matrix",
             "docking_currents", "docking_laws", "docking_wide", "figures_5_5_5_6", "thesis_path", "guidance_extras")
# how the tables name the rows on our geometries, not the thesis's (docs/guidance.md, "The thesis's geometry")
DEFAULT_NODES = "default nodes (ours)"
WIDE_NODES = "wide nodes (ours)"


def _report(args: argparse.Namespace) -> int:
    say = (lambda text: None) if args.quiet else (lambda text: print(text, file=sys.stderr))
    summary = build_report(args.out, args.workers, args.runs, say=say,
                           progress=not args.quiet and not args.json and sys.stderr.isatty())
    if args.json:
        from auv_cosim.orchestrator.jsonout import print_json

        print_json({"summary": summary})
    elif not args.quiet:
        print(f"report: {summary}")
    return 0


def build_report(out: Path, workers: int | None = None, runs: Path | None = None,
                 say: Callable[[str], None] = print, progress: bool = False) -> Path:
    """Every comparison into out/summary.md; `say` hears each stage, numbered, and each campaign
    shows its own progress bar on a terminal."""
    from .bundled import materialize

    out.mkdir(parents=True, exist_ok=True)
    total = len(CAMPAIGNS) + 2  # the inputs, each campaign, chapter 4's fields
    stages = iter(range(1, total + 1))
    say(f"[{next(stages)}/{total}] inputs and FMUs into {out / 'inputs'}")
    campaigns = materialize(out / "inputs", validation=False) / "campaigns"

    def sweep(name: str) -> CampaignResult:
        say(f"[{next(stages)}/{total}] campaign {name}")
        result = run_campaign(load_campaign(campaigns / f"{name}.toml"), (runs or out / "campaigns") / name,
                              workers=workers, say=say, progress=progress)
        if result.failed:
            raise UserError(f"campaign {name}: {len(result.failed)} case(s) failed; see "
                            f"{result.summary_csv}")
        return result

    parts = ["# auv-cosim against the thesis\n",
             "Every number below comes from a co-simulation of our FMUs (AuvPlant, AuvController, AuvGuidance) "
             "by the auv-cosim master; the campaign files are in examples/campaigns/. The thesis's numbers are "
             "copied from its figures and tables. Regenerate with `auv-cosim report OUTDIR`.\n"]
    chapter3, chapter5 = CAMPAIGNS[:3], CAMPAIGNS[3:9]
    parts += _chapter3(out / "chapter3", [sweep(n) for n in chapter3])
    say(f"[{next(stages)}/{total}] chapter 4's fields")
    parts += _chapter4(out / "chapter4")
    thesis, matrix, *others = (sweep(n) for n in chapter5)
    parts += _chapter5(out / "chapter5", thesis, matrix, *others)
    parts += _profiles(out / "profiles.md", matrix, sweep("thesis_path"))
    parts += _extras(out / "extras.md", sweep("guidance_extras"))
    summary = out / "summary.md"
    summary.write_text("\n".join(parts), encoding="utf-8")
    return summary


def _cases(result: CampaignResult) -> list[tuple[dict[str, Any], pd.DataFrame]]:
    """(settings, results) of every case of a finished campaign."""
    return [(case.settings, pd.read_csv(result.out_dir / "cases" / case.id / "results.csv"))
            for case in result.campaign.cases]


def _guidance_values(result: CampaignResult, settings: dict[str, Any]) -> dict[str, Any]:
    """The guidance's parameter values in a case: the wiring's, then the case's settings."""
    return {**result.campaign.wiring.components["guidance"].parameters,
            **{key.split(".", 1)[1]: value for key, value in settings.items() if key.startswith("guidance.")}}


def _profiles(path: Path, matrix: CampaignResult, variants: CampaignResult) -> list[str]:
    """profiles.md, the guidance profiles side by side (components/mission/profiles.py), and its link."""
    from ..mission.profiles import planned_corner, profiles_markdown, thesis_base
    from ..slaves.guidance import guidance_parameters

    def named(result: CampaignResult) -> list[tuple[str, dict[str, Any], dict[str, float]]]:
        return [(case.name, settings, errors) for case, (settings, errors) in zip(result.campaign.cases, _docking(result))]

    matrix_cases, cases = named(matrix), named(variants)
    # both campaigns fly examples/docking.toml, so either gives the wiring's guidance parameters
    corners = {name.split("_", 1)[0]: planned_corner(guidance_parameters(_guidance_values(variants, settings)),
                                                     [float(settings[f"plant.{k}0"]) for k in "xyz"])
               for name, settings, _ in thesis_base(matrix_cases) + cases if name.endswith("_test1")}
    path.write_text(profiles_markdown(matrix_cases, cases, corners), encoding="utf-8")
    return ["## Guidance profiles `tuned` and `thesis`\n",
            f"Both profiles side by side, and why the thesis path misses from off the axis: [{path.name}]({path.name}).\n"]


def _extras(path: Path, result: CampaignResult) -> list[str]:
    """extras.md, eq. 4.9, eq. 5.17, eqs. 5.7-5.8 and Definition 4.1 on the docking mission
    (components/mission/extras.py), and its link."""
    from ..mission.extras import extras_markdown

    cases = [(case.name, errors, frame) for case, (_, errors), (_, frame)
             in zip(result.campaign.cases, _docking(result), _cases(result))]
    path.write_text(extras_markdown(cases), encoding="utf-8")
    return ["## Eq. 4.9, eq. 5.17, eqs. 5.7-5.8 and Definition 4.1\n",
            f"Each on the docking mission through the FMUs, beside the mission without it: [{path.name}]({path.name}).\n"]


def _links(paths: list[Path], base: Path) -> str:
    return "\n".join(f"![{p.stem}]({p.relative_to(base.parent).as_posix()})" for p in paths) + "\n"


def _chapter3(out: Path, results: list[CampaignResult]) -> list[str]:
    from ..controller.figures import write_figures
    from ..controller.law_figures import draw_law_figures
    from ..controller.study import RUN_LENGTH, STEP, Case, metrics_table
    from ..controller.table import case_table, coefficient_table, gains_table

    out.mkdir(parents=True, exist_ok=True)
    runs: dict[Case, pd.DataFrame] = {}
    for result in results:
        for settings, frame in _cases(result):
            runs[Case(
                subsystem="heading" if float(settings["controller.psi_d"]) != 0.0 else "depth",
                law=str(settings.get("controller.heading_law", "smc")),
                noise=float(settings.get("plant.noise_amplitude", 0.0)) > 0.0,
                percent=float(settings.get("plant.perturbation_percent", 0.0)),
                switching=str(settings.get("controller.switching", "tanh")),
            )] = frame
    metrics = metrics_table(runs)
    metrics.to_csv(out / "metrics.csv", index=False)
    figures = draw_law_figures(out) + write_figures(runs, metrics, out)
    return [
        "## Chapter 3: sliding-mode, super-twisting and SDRE autopilots\n",
        f"Heading step to 60 deg and depth step to 10 m at 1.3 m/s, {RUN_LENGTH:g} s runs at a {STEP:g} s "
        "step; RMS over the whole run in deg (heading, fins) and m (depth); disturbance = the plant's "
        "0.01*rand(1) on every state derivative. docs/controller.md explains every difference from the thesis.\n",
        "### Pole-placement gains\n", gains_table(),
        "### Case Studies I and II: heading\n", case_table(metrics, "heading"),
        "### Case Studies I and II: depth\n", case_table(metrics, "depth"),
        *_like_for_like(out),
        "### Hydrodynamic-coefficient change, heading (thesis figure 3.15)\n", coefficient_table(metrics, "heading"),
        "### Hydrodynamic-coefficient change, depth (thesis figure 3.16)\n", coefficient_table(metrics, "depth"),
        "### Figures\n", _links(figures, out),
    ]


def _like_for_like(out: Path) -> list[str]:
    """Case Study II like for like, on the cores (the decoupled plant is no FMU): every law on the decoupled
    subsystems, then on the full 6-DOF plant, under the stated rules; then SMC under one change at a time."""
    from ..controller.decoupled import K_SIGMA_RULE, SHORT, causes, like_for_like
    from ..controller.table import causes_table, like_for_like_table, printed_gains_table

    decoupled, full = like_for_like(), like_for_like("6dof")
    lengths = dict(decoupled.groupby("subsystem")["T"].first())
    changes = causes(lengths)
    for name, frame in (("like_for_like", decoupled), ("like_for_like_6dof", full), ("causes", changes)):
        frame.to_csv(out / f"{name}.csv", index=False)
    rules = (f"K_sigma = the fin limit, {math.degrees(K_SIGMA_RULE):g} deg (thesis line 632: \"corresponding to "
             "the maximum value of the controller input\"), for SMC; the other laws have no K_sigma. Run length T "
             "= the first time at which our SMC's output RMS under the disturbance reaches the thesis's SMC value "
             "(55.9469 deg, 8.4761 m): one number per step is fitted, every other one is a prediction. "
             f"The {SHORT:g} s columns are our 6-DOF study's run length. Eq. 3.43 with n = 3 (Levant's constants).")
    return [
        "### Case Study II like for like: the decoupled subsystems (cores)\n",
        "The thesis's set-up as printed (section 3.4, line 772): the decoupled heading (v, r, psi) and depth "
        "(w, q, theta, z) subsystems, nonlinear as in its SDC forms (3.61)/(3.66) at u = 1.3 m/s, with 0.01*rand(1) "
        "on each state derivative of the channel; ideal fins. " + rules + " Run on the cores in this process: "
        "components/controller/decoupled.py.\n",
        like_for_like_table(decoupled),
        "### Case Study II, full 6-DOF plant under the same rules (cores)\n",
        "The same laws, rules and steps on the full plant with its disturbance on all 12 state derivatives (the "
        "rule's T fitted again on this plant's SMC).\n",
        like_for_like_table(full),
        "### Case Study II: which cause each number rules in or out (SMC)\n",
        "One change at a time from the like-for-like set-up, at its run lengths; docs/controller.md reads them.\n",
        causes_table(changes),
        "The thesis's printed gains on our linear models: eigenvalues of A - B k^T beside the poles it says they "
        "place.\n",
        printed_gains_table(),
    ]


def _chapter4(out: Path) -> list[str]:
    from ..guidance.chapter4_figures import draw_all

    figures = draw_all(out)
    return ["## Chapter 4: potential field and vector field\n",
            "Level sets and trajectories of the potential and (switching) weighted vector fields; failed "
            "potential-field trajectories are marked by their status. docs/guidance.md gives the geometry.\n",
            _links(figures, out)]


def _docking(result: CampaignResult) -> list[tuple[dict[str, Any], dict[str, float]]]:
    """(settings, docking metrics in cm and deg, named without "docking.") of every case, from the
    campaign's summary."""
    from .docking import DOCKING_METRIC

    scale = {"m": 100.0, "rad": 180.0 / math.pi}
    units = DOCKING_METRIC.units(True)
    return [(case.settings, {column.split(".", 1)[1]: float(row[column]) * scale.get(unit, 1.0)
                             for column, unit in units.items()})
            for case, (_, row) in zip(result.campaign.cases, result.summary.iterrows())]


def guidance_profile(settings: dict[str, Any]) -> str:
    """The case's AuvGuidance profile: `tuned` unless the campaign sets another."""
    return str(settings.get("guidance.profile", "tuned"))


Docking = Sequence[tuple[dict[str, Any], dict[str, float]]]


LAW_LABELS = {"smc_5_9": ", eq. 5.9"}  # a case's heading law, when not our chapter-3 SMC, in its row's label


def docking_sections(groups: Sequence[tuple[Docking, str]]) -> list[str]:
    """The like-for-like tables of the docking runs, ``groups`` of (cases, geometry label) in the order
    the rows go (the thesis's geometry first, labelled ""; ours after): the maxima of each guidance
    profile, law and speed profile beside the thesis's, then per source the tests at the dock and upstream."""
    from ..mission.tables import SPEEDS, TABLE_NUMBERS, docking_table, maxima_table, upstream_table

    results: dict[tuple[str, str], list[dict[str, float]]] = {}
    for rank, (cases, geometry) in enumerate(groups):
        ordered = sorted(cases, key=lambda case: (guidance_profile(case[0]) != "thesis",
                                                  str(case[0].get("controller.heading_law", "smc")) != "smc"))
        for settings, errors in ordered:
            law = LAW_LABELS.get(str(settings.get("controller.heading_law", "smc")), "")
            source = f"`{guidance_profile(settings)}`{law}{geometry}"
            results.setdefault((source, str(settings["guidance.speed_profile"])), []).append(errors)
    parts = ["### Maxima over the 9 tests, beside the thesis's\n", maxima_table(results)]
    for (source, speed), tests in results.items():
        parts += [f"### Guidance profile {source}, {SPEEDS[speed]}: at the dock (thesis Table "
                  f"{TABLE_NUMBERS[speed]})\n",
                  docking_table(tests, speed),
                  f"### Guidance profile {source}, {SPEEDS[speed]}: upstream and along the path\n",
                  upstream_table(tests)]
    return parts


def _wide_note(wide: CampaignResult) -> str:
    """What the rows on docking_wide.toml's nodes are, with the geometry of its test 1 computed."""
    from ..guidance.geometry import DockingGeometry
    from ..mission.profiles import planned_corner
    from ..slaves.guidance import guidance_parameters

    settings = wide.campaign.cases[0].settings
    params = guidance_parameters(_guidance_values(wide, settings))
    start = [float(settings[f"plant.{k}0"]) for k in "xyz"]
    angle, before_end = planned_corner(params, start)
    region = DockingGeometry.from_nodes(params.node1, params.node2, params.node3).region_radius
    return (f"The rows `thesis`, {WIDE_NODES} fly the same starts and profile with the sensor nodes N1, N2 at "
            f"({params.node1[0]:g}, {params.node1[1]:g}) and ({params.node2[0]:g}, {params.node2[1]:g}) and a "
            f"switching period Delta_s of {params.switch_length:g} m (examples/campaigns/docking_wide.toml): a "
            f"geometry of ours, not the thesis's, which prints none. Its docking region is 2D = {region:.0f} m, so "
            f"the starts stay inside it, and test 1's path turns onto the axis ({angle:.0f} deg) {before_end:.0f} m "
            "before its end, where on docking_matrix.toml's nodes the turn comes too late to settle (docs/guidance.md, "
            "\"Why the thesis path misses\"); on both, the path ends short of N3 and the vehicle flies its last "
            "segment on to N3's plane.")


def _thesis_note(thesis: CampaignResult) -> str:
    """What the rows on the thesis's geometry are, its numbers read from the campaign's guidance parameters."""
    from ..guidance.geometry import DockingGeometry
    from ..slaves.guidance import guidance_parameters

    params = guidance_parameters(_guidance_values(thesis, thesis.campaign.cases[0].settings))
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    return (f"The rows without a geometry label fly the thesis's geometry (examples/campaigns/thesis_matrix.toml; "
            f"docs/guidance.md, \"The thesis's geometry\", derives it): N1, N2 at ({params.node1[0]:g}, "
            f"{params.node1[1]:g}) and ({params.node2[0]:g}, {params.node2[1]:g}), D = {geometry.radius:.0f} m from N3, "
            f"Delta_s = {params.switch_length:g} m, so that the `thesis` path ends at N3 itself. Its 9 starts, "
            f"{math.dist([float(thesis.campaign.cases[0].settings[f'plant.{k}0']) for k in 'xy'], geometry.dock[:2]):.0f} m "
            f"from N3 inside 2D = {geometry.region_radius:.0f} m, follow the pattern of the thesis's rows (mirrored "
            "pairs, test 9 off the axis; the campaign file says how). `thesis` is our chapter-3 SMC on the LOS "
            "commands; `thesis`, eq. 5.9 the same SMC on eq. 5.9's heading and pitch commands (docs/controller.md). "
            f"The rows labelled {DEFAULT_NODES!r} are examples/campaigns/docking_matrix.toml: both profiles on our "
            "default nodes (-250, -+80, 20), 9 starts of ours 490 m out (10 and 20 deg either side at 10 m and 30 m, "
            "one on the axis). ")


def _chapter5(out: Path, thesis: CampaignResult, matrix: CampaignResult, currents: CampaignResult,
              laws: CampaignResult, wide: CampaignResult, auv_figures: CampaignResult) -> list[str]:
    from ..controller.table import markdown
    from ..mission.arrival import UPSTREAM_PLANES
    from ..mission.figures import draw_docking
    from ..mission.fmu_figures import draw_fmu_figures
    from ..mission.guidance_figures import draw_guidance_figures
    from ..slaves.guidance import guidance_parameters

    out.mkdir(parents=True, exist_ok=True)
    law_figures = draw_guidance_figures(out)
    fmu_figures = draw_fmu_figures([(case.name, guidance_parameters(_guidance_values(auv_figures, settings)), frame)
                                    for case, (settings, frame) in zip(auv_figures.campaign.cases, _cases(auv_figures))],
                                   out)
    figures: list[Path] = []
    drawn: set[tuple[str, str]] = set()
    for result, geometry in ((thesis, "thesis_geometry"), (matrix, "default_nodes")):
        for settings, frame in _cases(result):
            law = str(settings.get("controller.heading_law", "smc"))
            key = (guidance_profile(settings), law, str(settings["guidance.speed_profile"]), geometry)
            if key not in drawn:  # test 1 of each profile, law and geometry, like the thesis's figures
                drawn.add(key)
                figures += draw_docking(frame, guidance_parameters(_guidance_values(result, settings)),
                                        out / f"test1_{key[0]}_{'' if law == 'smc' else law + '_'}{key[2]}_{geometry}")
    current_rows = []
    for settings, e in _docking(currents):
        north, east = float(settings.get("plant.current_north", 0.0)), float(settings.get("plant.current_east", 0.0))
        origin = (math.degrees(math.atan2(-east, -north)) + 360.0) % 360.0
        current_rows.append([f"{origin:.0f}", e["lateral"], e["vertical"], e["dpsi"], e["dtheta"], e["time"]])
    by_law: dict[str, list[dict[str, float]]] = {}
    for settings, e in _docking(laws):
        by_law.setdefault(str(settings["controller.heading_law"]), []).append(e)
    law_table = [[law, *(max(abs(e[k]) for e in errors) for k in ("lateral", "vertical", "dpsi", "dtheta"))]
                 for law, errors in by_law.items()]
    near, far = sorted(UPSTREAM_PLANES)
    return [
        "## Chapter 5: the docking mission\n",
        "Like for like with the thesis's Tables 5.3/5.4 (docs/docking.md gives the definitions and why): Δx is the "
        "lateral and Δz the vertical miss (positive to starboard of and below the dock's axis), Δψ and Δθ the "
        "heading and pitch errors against the axis, all where the vehicle crosses the docking plane, interpolated "
        "between communication points: the plane normal to the axis through the dock N3, for both profiles. Δy is "
        "how far past the dock along the axis the "
        "vehicle is where the run stopped (the first communication point past the plane). The same miss and angles "
        f"at the planes {far:g} m and {near:g} m short of the dock, and the RMS of the guidance's distance from its "
        "predefined path over docking preparation (components/mission/arrival.py). The guidance profile `thesis` "
        "flies chapter 4's path without our run-in and smoothing, by plain LOS; `tuned` is our default "
        "(docs/guidance.md). The thesis does not print its starts: ours are our own choice. " + _thesis_note(thesis)
        + _wide_note(wide) + "\n",
        *docking_sections([(_docking(thesis), ""), (_docking(matrix), f", {DEFAULT_NODES}"),
                           (_docking(wide), f", {WIDE_NODES}")]),
        "### Ocean current of 0.2 m/s from 8 directions (test 1's start, constant speed, `tuned`; not in the "
        "thesis)\n",
        "With a cross current the vehicle crabs: its heading differs from the axis by asin(0.2/1.3) = 8.8 deg "
        "while its track stays on the axis (integral LOS, docs/guidance.md). Target: lateral <= 10 cm.\n",
        markdown(["current from (deg)", "lateral (cm)", "vertical (cm)", "dpsi (deg)", "dtheta (deg)",
                  "arrival (s)"], current_rows),
        "### Each control law over the 9 starts, constant speed, `tuned` (max abs errors at the dock)\n",
        markdown(["law", "lateral (cm)", "vertical (cm)", "dpsi (deg)", "dtheta (deg)"], law_table),
        "### Figures 5.5 and 5.6: the AUV model through the FMUs on the thesis's geometry\n",
        "examples/campaigns/figures_5_5_5_6.toml: the `thesis` profile with the captions' constant (5.5) and "
        "switching (5.6) weights, our SMC, plain LOS, 1.3 m/s.\n", _links(fmu_figures, out),
        "### Figures of the guidance laws, from the cores (thesis figures 5.4-5.6 on our nodes, kinematic vehicle)\n",
        _links(law_figures, out),
        "### Figures (test 1 of each profile)\n", _links(figures, out),
    ]
