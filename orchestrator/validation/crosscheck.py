"""`auv-cosim crosscheck DIR`: import the models of an FMI Cross-Check tree, as an importing tool.

The tree is laid out as the modelica/fmi-cross-check repository (its rules,
FMI-CROSS-CHECK-RULES.md, 9.1.5 and 9.2.4): every model is a folder
``fmus/2.0/cs/<platform>/<tool>/<version>/<model>/`` with ``<model>.fmu``,
``<model>_ref.csv``, ``<model>_ref.opt`` and, if it has inputs,
``<model>_in.csv``. Each model of this platform is validated as `validate`
does and its result written to
``results/2.0/cs/<platform>/auv-cosim/<our version>/<tool>/<version>/<model>/``:
one of the files ``passed``, ``failed`` or ``rejected``, a ``README.md`` with
how it was run and, unless passed, why not, and ``<model>_out.csv`` (the
computed signals) when it ran.

Verdicts: *rejected*, the model cannot be imported (no FMU, no binary for this
platform, not FMI 2.0 co-simulation, missing or invalid files); *failed*, it
ran but a signal does not match, it stopped before the reference ends, or the
FMU failed, crashed or hung (each FMU runs in a worker process of its own,
orchestrator/slaves/isolation.py, so a crash costs only its verdict); *passed*, every
signal matches up to the reference's end.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .. import __version__
from ..errors import UserError
from ..paths import inside

TOOL = "auv-cosim"
VERDICTS = ("passed", "failed", "rejected")
TIMEOUT = 60.0  # s an FMI call (one step, one get) may take


@dataclass(frozen=True)
class Outcome:
    model: str
    tool: str
    version: str
    verdict: str
    reason: str
    results: str  # the folder of its result files


def platform() -> str:
    from fmpy import platform as this

    return this


def find_models(tree: Path, platform_name: str) -> tuple[list[Path], list[Path]]:
    """The model folders of FMI 2.0 co-simulation FMUs for a platform, in a Cross-Check tree
    (its root, or its fmus/ folder); those marked notCompliantWithLatestRules are skipped. Second:
    the tool, version or model folders that are symlinks out of the tree, not followed."""
    if not tree.is_dir():
        raise UserError(f"{tree}: no such folder")
    fmus = tree if (tree / "2.0").is_dir() and not (tree / "fmus").is_dir() else tree / "fmus"
    base = fmus / "2.0" / "cs" / platform_name
    if base.exists():
        inside(base, tree)
    level, escaping = [base], []
    for _ in range(3):  # <tool>/<version>/<model>
        below = [entry for folder in level if folder.is_dir() for entry in sorted(folder.iterdir()) if entry.is_dir()]
        escaping += [entry for entry in below if not _within(entry, tree)]
        level = [entry for entry in below if _within(entry, tree)]
    folders = [f for f in level if not (f / "notCompliantWithLatestRules").exists()]
    if not folders and not escaping:
        raise UserError(f"{tree}: no model under {base} (the Cross-Check layout is "
                        "fmus/2.0/cs/<platform>/<tool>/<version>/<model>/<model>.fmu)")
    return folders, escaping


def _within(path: Path, root: Path) -> bool:
    try:
        inside(path, root)
    except UserError:
        return False
    return True


def check_model(folder: Path, platform_name: str, exchange: str, results: Path,
                call_timeout: float = TIMEOUT, tree: Path | None = None,
                results_root: Path | None = None) -> tuple[str, str]:
    """Validate one model, its FMU in a worker process, and write its result files; (verdict, reason).
    Nothing is read through a link out of `tree` (default: the model's folder), and nothing written
    through one out of `results_root` (default: results)."""
    from ..results.tables import write_table
    from .validate import SimulationFailed, format_report, validate

    name = folder.name
    fmu, reference, options = folder / f"{name}.fmu", folder / f"{name}_ref.csv", folder / f"{name}_ref.opt"
    inputs = folder / f"{name}_in.csv"
    written = results_root or results
    inside(results, written)
    lines: list[str] = []
    try:
        for read in (fmu, reference, options, inputs):
            if read.exists() and not _within(read, tree or folder):
                raise UserError(f"{read.name} is a symlink out of the tree (to {read.resolve()}); not followed")
        if not fmu.is_file():
            raise UserError(f"no {fmu.name}" + (" (the exporter gives a .nofmu)" if (folder / f"{name}.nofmu").exists()
                                                 else ""))
        _check_platform(fmu, platform_name)
        for required in (reference, options):
            if not required.is_file():
                raise UserError(f"no {required.name}")
        report = validate(fmu, inputs if inputs.is_file() else None, reference, options, None, exchange,
                          call_timeout)
    except SimulationFailed as exc:
        verdict, reason = "failed", str(exc).replace(f"{folder}/", "")
    except UserError as exc:
        verdict, reason = "rejected", str(exc).replace(f"{folder}/", "")
    else:
        lines = format_report(report, Path(reference.name))
        results.mkdir(parents=True, exist_ok=True)
        write_table(inside(results / f"{name}_out.csv", written), report.result.time,
                    {n: (report.variables[n].type, report.result.columns[n]) for n in report.result.columns})
        verdict, reason = _verdict(report)
    _write_results(results, verdict, reason, lines, folder, exchange, written)
    return verdict, reason


def _check_platform(fmu: Path, platform_name: str) -> None:
    from fmpy import supported_platforms

    from ..slaves.description import read_fmu

    read_fmu(fmu)  # FMI 2.0 co-simulation, or a UserError that says why not
    have = supported_platforms(str(fmu))
    if platform_name not in have:
        raise UserError(f"{fmu.name} has no binary for {platform_name} (it has: {', '.join(have) or 'none'})")


def _verdict(report: Any) -> tuple[str, str]:
    failing = [c.name for c in report.checks if not c.passed]
    if failing:
        reason = f"{len(failing)} of {len(report.checks)} signals do not match the reference: {', '.join(failing)}"
        return "failed", reason + ("; they would all pass with the other exchange convention"
                                   if report.other_exchange_passes else "")
    reference_end = report.reference_end
    if report.stopped and report.stopped.time < reference_end - 1e-9 * max(1.0, abs(reference_end)):
        return "failed", (f"the FMU asked to terminate at t={report.stopped.time:g} s, before the reference ends "
                          f"({reference_end:g} s); the signals match up to there")
    return "passed", ""


def _write_results(folder: Path, verdict: str, reason: str, lines: list[str], model: Path, exchange: str,
                   root: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    for old in VERDICTS:
        inside(folder / old, root).unlink(missing_ok=True)
    inside(folder / verdict, root).touch()
    run = f"auv-cosim validate {model.name}.fmu" + (f" --input {model.name}_in.csv"
                                                      if (model / f"{model.name}_in.csv").is_file() else "")
    run += f" --reference {model.name}_ref.csv --opt {model.name}_ref.opt" + (
        f" --exchange {exchange}" if exchange != "consistent" else "")
    text = [f"# {model.name}: {verdict}", "",
            f"Imported with {TOOL} {__version__} (`auv-cosim crosscheck`, {exchange} exchange: "
            + ("outputs read with the inputs of the same time" if exchange == "consistent"
               else "outputs read right after each step") + ").", "",
            "Reproduce in the model's folder:", "", f"    {run}", ""]
    if reason:
        text += ["## Why not passed" if verdict != "passed" else "## Note", "", reason, ""]
    if lines:
        text += ["## Validation", "", "```", *lines, "```", ""]
    inside(folder / "README.md", root).write_text("\n".join(text))


def run_tree(tree: Path, results_root: Path, platform_name: str, exchange: str,
             call_timeout: float = TIMEOUT) -> list[Outcome]:
    """Every model of the tree for the platform; a folder that is a symlink out of the tree is rejected
    unread, and no result is written through a symlink out of results_root."""
    outcomes = []
    folders, escaping = find_models(tree, platform_name)
    for folder in folders:
        version_dir, tool_dir = folder.parent, folder.parent.parent
        results = (results_root / "2.0" / "cs" / platform_name / TOOL / __version__ / tool_dir.name
                   / version_dir.name / folder.name)
        verdict, reason = check_model(folder, platform_name, exchange, results, call_timeout, tree, results_root)
        outcomes.append(Outcome(folder.name, tool_dir.name, version_dir.name, verdict, reason, str(results)))
    for link in escaping:  # a tool, version or model folder
        outcomes.append(Outcome(link.name, str(link.parent.relative_to(tree)), "", "rejected",
                                f"{link.relative_to(tree)} is a symlink out of the tree (to {link.resolve()}); "
                                "not followed", ""))
    return outcomes


def summary_table(outcomes: list[Outcome]) -> list[str]:
    rows = [("model", "exporter", "result", "reason")] + [
        (o.model, f"{o.tool} {o.version}", o.verdict, o.reason) for o in outcomes]
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r[:3], widths)) + "  " + r[3] for r in rows]
    counts = ", ".join(f"{sum(o.verdict == v for o in outcomes)} {v}" for v in VERDICTS)
    return [line.rstrip() for line in lines] + [f"{len(outcomes)} models: {counts}"]
