"""`auv-cosim crosscheck-export DIR`: our three FMUs as an exporting tool submits them to the FMI Cross-Check.

The layout and files are those of the Cross-Check rules (modelica/fmi-cross-check,
FMI-CROSS-CHECK-RULES.md 9.1.4 and 9.1.5, and its README):
``DIR/fmus/2.0/cs/<platform>/auv-cosim/<version>/<Model>/`` with ``<Model>.fmu``,
``<Model>_in.csv``, ``<Model>_ref.csv``, ``<Model>_ref.opt``, a ``README.md``
describing the FMU and a ``LICENSE.txt``. A model folder holds one reference, so
each FMU carries one of its shipped cases (examples/validation, computed on the
cores); `auv-cosim crosscheck DIR` imports the tree back.
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path
from typing import Any

from auv_cosim.orchestrator import __version__
from auv_cosim.orchestrator.exits import EXIT_OK
from auv_cosim.orchestrator.validation.crosscheck import TOOL, platform
from auv_cosim.orchestrator.errors import UserError

# the case each FMU is submitted with: the one that exercises most of its outputs
EXPORTED = {"AuvPlant": "combined_step", "AuvController": "heading_step", "AuvGuidance": "docking"}

_ABOUT = {
    "AuvPlant": "the 6-DOF NPS AUV II vehicle dynamics (thesis ch. 2): rudder, stern planes, bow planes and "
                "propeller shaft speed in; position, attitude and body velocities out",
    "AuvController": "the heading, depth and surge autopilots (sliding mode by default; thesis ch. 3): the "
                     "vehicle's state and the references in; rudder, stern plane and shaft speed commands out",
    "AuvGuidance": "potential-field homing, vector-field docking and 3-D line-of-sight guidance (thesis ch. 4): "
                   "the vehicle's position, heading, pitch and speed in; heading, depth and speed references, the "
                   "phase and the distance to the dock out",
}

LICENSE = """MIT License

Copyright (c) 2026 the auv-cosim authors

Permission is hereby granted, free of charge, to any person obtaining a copy
of this software and associated documentation files (the "Software"), to deal
in the Software without restriction, including without limitation the rights
to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
copies of the Software, and to permit persons to whom the Software is
furnished to do so, subject to the following conditions:

The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
"""


def export(dest: Path, fmus: Path | None = None) -> list[Path]:
    """Write the Cross-Check tree of our FMUs under dest; returns the model folders."""
    from .bundled import built_fmus, examples_source

    fmus = fmus or built_fmus()
    cases = examples_source() / "validation"
    base = dest / "fmus" / "2.0" / "cs" / platform() / TOOL / __version__
    folders = []
    for model, case in EXPORTED.items():
        fmu = fmus / f"{model}.fmu"
        if not fmu.is_file():
            raise UserError(f"{fmu}: no such FMU (build them with auv-cosim build, or leave out --fmus)")
        folder = base / model
        folder.mkdir(parents=True, exist_ok=True)
        shutil.copy2(fmu, folder / fmu.name)
        for suffix in ("_in.csv", "_ref.csv", "_ref.opt"):
            shutil.copy2(cases / model / case / f"{model}{suffix}", folder / f"{model}{suffix}")
        (folder / "README.md").write_text(_readme(model, case))
        (folder / "LICENSE.txt").write_text(LICENSE)
        folders.append(folder)
    return folders


def _readme(model: str, case: str) -> str:
    return f"""# {model}

{model}.fmu is {_ABOUT[model]}. It is an FMI 2.0 co-simulation FMU built by
{TOOL} {__version__} with pythonfmu 0.7.0 (https://github.com/NTNU-IHB/PythonFMU):
a Python model behind a C wrapper, so the importing host needs a Python 3
interpreter with numpy and scipy (`auv-cosim env` prints the environment a host written in C
needs: libpython preloaded and PYTHONPATH).

## Reference

The case `{case}` of examples/validation/{model} in the auv-cosim repository,
computed on the model's plain-Python core, which the FMU wraps. The inputs of a
row hold until the next row. The reference at t_k is the output for the
inputs of t_k: an output that depends directly on an input is read after that
input is set. A master that reads the outputs right after each step instead
(fmpy's simulate_fmu, FMUComplianceChecker) sees such an output one step
later: the Reals stay inside the Cross-Check band, while an Integer or Boolean
output (the guidance's waypoint_index, phase and done) switches one step late.
`auv-cosim validate --exchange delayed` reproduces those masters' results.

Reproduce with auv-cosim in this folder:

    auv-cosim validate {model}.fmu --input {model}_in.csv --reference {model}_ref.csv --opt {model}_ref.opt

## License

MIT, see LICENSE.txt.
"""


def register(sub: Any, common: argparse.ArgumentParser) -> None:
    parser = sub.add_parser("crosscheck-export", parents=[common],
                            help="write our FMUs with their references in the FMI Cross-Check layout",
                            description="Write AuvPlant, AuvController and AuvGuidance with an input, reference "
                                        "and options file each, a README.md and a LICENSE.txt, under "
                                        "DIR/fmus/2.0/cs/<platform>/auv-cosim/<version>/<Model>/, as the FMI "
                                        "Cross-Check rules ask of an exporting tool.")
    parser.add_argument("dir", type=Path, metavar="DIR", help="the tree's root (created)")
    parser.add_argument("--fmus", type=Path, metavar="DIR",
                        help="take the FMUs from here (default: built from the installed sources, cached)")
    parser.add_argument("--json", action="store_true", help="print the model folders written as one JSON document")
    parser.set_defaults(handler=_export)


def _export(args: argparse.Namespace) -> int:
    folders = export(args.dir, args.fmus)
    if args.json:
        from auv_cosim.orchestrator.jsonout import print_json

        print_json({"models": folders})
    elif not args.quiet:
        print("\n".join(str(folder) for folder in folders))
        print(f"check with: auv-cosim crosscheck {args.dir}")
    return EXIT_OK
