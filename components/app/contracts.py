"""Role contracts: the interface a plant, controller or guidance FMU must have (docs/interfaces.md).

`check_fmu` runs fmpy's validation of the modelDescription and compares the
FMU's variables with the role's contract: a missing variable or a wrong
causality, type or unit does not conform; an absent optional input, an extra
output and a unit that is only named differently are notes. `auv-cosim check`
is its command line.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass, field
from pathlib import Path

from auv_cosim.orchestrator.errors import UserError, with_article
from auv_cosim.orchestrator.slaves.description import FmuInfo, Unit, read_fmu

# the contracts' units as FMI 2.0 BaseUnits: exponents of (kg, m, s, A, K, mol, cd, rad) and factor to SI
UNITS = {
    "m": Unit((0, 1, 0, 0, 0, 0, 0, 0), 1.0, 0.0),
    "m/s": Unit((0, 1, -1, 0, 0, 0, 0, 0), 1.0, 0.0),
    "rad": Unit((0, 0, 0, 0, 0, 0, 0, 1), 1.0, 0.0),
    "rad/s": Unit((0, 0, -1, 0, 0, 0, 0, 1), 1.0, 0.0),
    "rpm": Unit((0, 0, -1, 0, 0, 0, 0, 1), 2.0 * math.pi / 60.0, 0.0),
}


@dataclass(frozen=True)
class Port:
    name: str
    causality: str  # input | output
    type: str  # Real | Integer | Boolean
    unit: str | None  # None for Integer and Boolean
    meaning: str
    required: bool = True


def _real(causality: str, unit: str, names: str, meaning: str, required: bool = True) -> list[Port]:
    return [Port(name, causality, "Real", unit, meaning, required) for name in names.split()]


CONTRACTS: dict[str, tuple[Port, ...]] = {
    "plant": (
        *_real("input", "rad", "delta_r", "rudder; positive turns the vehicle to port"),
        *_real("input", "rad", "delta_s", "stern plane; positive pitches the nose down"),
        *_real("input", "rad", "delta_b", "bow plane"),
        *_real("input", "rpm", "n", "propeller shaft speed"),
        *_real("input", "m/s", "current_north current_east current_down", "ocean current (NED)"),
        *_real("output", "m", "x y z", "position (NED; z is depth, positive down)"),
        *_real("output", "rad", "phi theta psi", "Euler angles (SNAME; psi not wrapped)"),
        *_real("output", "m/s", "u v w", "linear velocity (body)"),
        *_real("output", "rad/s", "p q r", "angular velocity (body)"),
    ),
    "controller": (
        *_real("input", "m/s", "u v w", "linear velocity (body)"),
        *_real("input", "rad/s", "p q r", "angular velocity (body)"),
        *_real("input", "rad", "phi theta psi", "Euler angles (SNAME)"),
        *_real("input", "m", "z", "depth, positive down"),
        *_real("input", "rad", "psi_d theta_d", "desired heading and pitch"),
        *_real("input", "m", "z_d", "desired depth"),
        *_real("input", "m/s", "u_d", "desired surge speed"),
        *_real("input", "rad/s", "r_d q_d", "desired yaw and pitch rate (feedforward)", required=False),
        *_real("input", "m/s2", "u_d_dot", "desired surge acceleration (feedforward)", required=False),
        *_real("output", "rad", "delta_r delta_s", "rudder and stern-plane commands"),
        *_real("output", "rpm", "n", "shaft speed command"),
    ),
    "guidance": (
        *_real("input", "m", "x y z", "vehicle position (NED)"),
        *_real("input", "rad", "psi theta", "vehicle heading and pitch"),
        *_real("input", "m/s", "u", "vehicle surge velocity"),
        *_real("output", "rad", "psi_d theta_d", "desired heading in [-pi, pi) and pitch"),
        *_real("output", "m", "z_d", "desired depth"),
        *_real("output", "m/s", "u_d", "desired surge speed"),
        Port("waypoint_index", "output", "Integer", None, "active waypoint"),
        Port("phase", "output", "Integer", None, "0 homing, 1 docking preparation, 2 arrived (3 failed)"),
        *_real("output", "m", "cross_track_error vertical_track_error distance_to_dock", "path errors, range"),
        Port("done", "output", "Boolean", None, "mission over"),
        Port("failed", "output", "Boolean", None, "the mission failed (a natural fail_when)", required=False),
    ),
}
ROLES = tuple(CONTRACTS)


@dataclass
class Report:
    fmu: Path
    role: str
    guessed: bool
    validation: list[str]
    errors: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def conforms(self) -> bool:
        return not self.validation and not self.errors


def check_fmu(path: Path, role: str | None = None) -> Report:
    """Validate an FMU and check it against a role's contract (guessed when role is None).
    Raises UserError for a file that is no usable FMI 2.0 co-simulation FMU."""
    from fmpy.validation import validate_fmu

    info = read_fmu(path)
    guessed = role is None
    if role is None:
        role = guess_role(info)
    elif role not in CONTRACTS:
        raise UserError(f"unknown role {role!r}; roles: {', '.join(ROLES)}")
    report = Report(path, role, guessed, validate_fmu(str(path)))
    contract = CONTRACTS[role]
    for port in contract:
        _check_port(report, info, port)
    named = {p.name for p in contract}
    for v in info.variables.values():
        if v.name not in named and v.causality in ("input", "output"):
            what = ("keeps its start value unless connected" if v.causality == "input"
                    else "not part of the contract")
            report.notes.append(f"{v.name}: extra {v.causality} {v.type}{_unit_text(v.unit)}, {what}")
    return report


def guess_role(info: FmuInfo) -> str:
    """The role whose required inputs and outputs the FMU has most of, if it has most of them."""
    def score(role: str) -> float:
        required = [p for p in CONTRACTS[role] if p.required]
        found = sum(1 for p in required if (v := info.variables.get(p.name)) is not None and v.causality == p.causality)
        return found / len(required)

    ranked = sorted(ROLES, key=score, reverse=True)
    best, runner_up = score(ranked[0]), score(ranked[1])
    if best < 0.5 or best == runner_up:
        raise UserError(f"{info.path}: cannot tell the role from its variables (best match {ranked[0]}, "
                        f"{best:.0%} of its required inputs and outputs); give --role {'|'.join(ROLES)}")
    return ranked[0]


def _check_port(report: Report, info: FmuInfo, port: Port) -> None:
    expected = f"{port.causality} {port.type}{_unit_text(port.unit)}"
    variable = info.variables.get(port.name)
    if variable is None:
        if port.required:
            report.errors.append(f"{port.name}: missing; the contract wants {expected} ({port.meaning})")
        else:
            report.notes.append(f"{port.name}: optional {expected} not present ({port.meaning})")
        return
    if variable.causality != port.causality:
        report.errors.append(f"{port.name}: is {with_article(variable.causality)}, "
                             f"the contract wants {with_article(port.causality)}")
    if variable.type != port.type:
        report.errors.append(f"{port.name}: is {variable.type}, the contract wants {port.type}")
        return
    if port.unit is None:
        return
    if variable.unit is None:
        report.notes.append(f"{port.name}: declares no unit; the contract's is [{port.unit}] ({port.meaning})")
        return
    if variable.unit == port.unit:
        return
    theirs, ours = info.units.get(variable.unit), UNITS[port.unit]
    comparable = theirs is not None and theirs.dimension == ours.dimension and theirs.offset == ours.offset
    if comparable and math.isclose(theirs.factor, ours.factor, rel_tol=1e-12):
        report.notes.append(f"{port.name}: unit named [{variable.unit}], the same as the contract's [{port.unit}]")
    elif comparable:
        report.errors.append(f"{port.name}: in [{variable.unit}], the contract wants [{port.unit}] "
                             f"(1 {variable.unit} = {theirs.factor / ours.factor:.6g} {port.unit})")
    else:
        report.errors.append(f"{port.name}: in [{variable.unit}], the contract wants [{port.unit}]")


def _unit_text(unit: str | None) -> str:
    return f" [{unit}]" if unit else ""


# -- command line ------------------------------------------------------------------------

def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    from auv_cosim.orchestrator.jsonout import json_option

    parser = subparsers.add_parser(
        "check", parents=[common], help="check an FMU against the plant, controller or guidance contract",
        description="Validate an FMU's modelDescription with fmpy and compare its variables with the contract of "
                    "a role (docs/interfaces.md): names, causality, type and unit. Missing variables and wrong "
                    "causality, type or unit do not conform; absent optional inputs and extra variables are notes. "
                    "Exit status 0 if the FMU conforms, 1 if it does not, 2 if it is no usable FMI 2.0 "
                    "co-simulation FMU or its role cannot be guessed.")
    parser.add_argument("fmu", type=Path, help="FMU file")
    parser.add_argument("--role", choices=ROLES, help="the role to check against (default: guessed from the "
                                                      "FMU's variables)")
    json_option(parser, "the report")
    parser.set_defaults(handler=_check)


def _check(args: argparse.Namespace) -> int:
    from auv_cosim.orchestrator.exits import EXIT_FAILED, EXIT_OK
    from auv_cosim.orchestrator.jsonout import print_json

    report = check_fmu(args.fmu, args.role)
    if args.json:
        print_json({"fmu": report.fmu, "role": report.role, "guessed": report.guessed, "conforms": report.conforms,
                    "validation": report.validation, "errors": report.errors, "notes": report.notes})
        return EXIT_OK if report.conforms else EXIT_FAILED
    if args.quiet:  # the exit status says whether it conforms
        return EXIT_OK if report.conforms else EXIT_FAILED
    how = "guessed from its variables; use --role to choose" if report.guessed else "as given"
    print(f"{report.fmu}: checked as a {report.role} ({how})")
    if report.validation:
        print(f"fmpy validation: {len(report.validation)} problem(s)")
        for problem in report.validation:
            print(f"  problem  {problem}")
    else:
        print("fmpy validation: valid")
    for error in report.errors:
        print(f"  error    {error}")
    for note in report.notes:
        print(f"  note     {note}")
    required = sum(p.required for p in CONTRACTS[report.role])
    verdict = "CONFORMS" if report.conforms else "DOES NOT CONFORM"
    print(f"{verdict} to the {report.role} contract ({required} required variables): "
          f"{len(report.errors)} error(s), {len(report.validation)} validation problem(s), {len(report.notes)} note(s)")
    return EXIT_OK if report.conforms else EXIT_FAILED
