"""What a non-Python host needs to load auv-cosim's FMUs on this machine (`auv-cosim env`).

A pythonfmu FMU's binary embeds the Python interpreter but does not link
libpython: its Python symbols are resolved from the process, so the host
must load libpython globally first (LD_PRELOAD, or dlopen with RTLD_GLOBAL
before dlopen of the FMU). The embedded interpreter then finds its standard
library through PYTHONHOME, as the host executable tells it nothing, and the
FMU's imports (pythonfmu, numpy, scipy) through PYTHONPATH.
"""

from __future__ import annotations

import argparse
import importlib.util
import shlex
import sys
import sysconfig
from dataclasses import dataclass
from pathlib import Path

from ..errors import UserError

# imported by the FMUs' Python code: pythonfmu's slave API, the models' numerics
FMU_IMPORTS = ("pythonfmu", "numpy", "scipy")


@dataclass(frozen=True)
class HostEnvironment:
    libpython: Path
    python_home: Path
    python_path: tuple[Path, ...]

    def variables(self) -> dict[str, str]:
        return {"LD_PRELOAD": str(self.libpython), "PYTHONHOME": str(self.python_home),
                "PYTHONPATH": ":".join(str(p) for p in self.python_path)}


def host_environment() -> HostEnvironment:
    """The settings for this interpreter (the one whose packages the FMUs will import); raises
    UserError where a non-Python host cannot load them at all."""
    if not sys.platform.startswith("linux"):
        raise UserError(f"auv-cosim env knows Linux hosts (binaries/linux64); this is {sys.platform}")
    if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        raise UserError(f"{sys.executable} is built without a shared libpython, so no non-Python host can load "
                        "pythonfmu FMUs with it; use a Python built with --enable-shared")
    libdir = Path(sysconfig.get_config_var("LIBDIR"))
    name = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY")
    libpython = libdir / name
    if not libpython.is_file():
        raise UserError(f"{libpython}: libpython of {sys.executable} not found")
    packages = sysconfig.get_paths()
    python_path = tuple(dict.fromkeys(Path(packages[key]) for key in ("purelib", "platlib")))  # often one folder
    missing = [name for name in FMU_IMPORTS if importlib.util.find_spec(name) is None]
    if missing:
        raise UserError(f"{', '.join(missing)} not installed in {sys.prefix}: the FMUs import them")
    return HostEnvironment(libpython, Path(sys.base_prefix), python_path)


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    parser = subparsers.add_parser(
        "env", parents=[common], help="print the settings a non-Python host needs to load our FMUs",
        description="Print the environment that lets a non-Python FMI host (a C, C++ or Java program, libcosim's "
                    "cosim, OMSimulator, ...) load the pythonfmu FMUs built by `auv-cosim build` on this "
                    "machine: libpython preloaded, the Python home and the package folders of this "
                    "installation. Use: eval \"$(auv-cosim env)\" before starting the host.")
    parser.add_argument("--format", choices=("sh", "env"), default="sh",
                        help="sh: export lines for a POSIX shell (default); env: NAME=VALUE lines")
    parser.add_argument("--json", action="store_true", help="print the variables as one JSON object on stdout")
    parser.set_defaults(handler=_env)


def _env(args: argparse.Namespace) -> int:
    from ..exits import EXIT_OK

    variables = host_environment().variables()
    if args.json:
        from ..jsonout import print_json

        print_json(variables)
        return EXIT_OK
    if args.format == "env":
        for name, value in variables.items():
            print(f"{name}={value}")
        return EXIT_OK
    print("# auv-cosim's pythonfmu FMUs in a non-Python host: libpython loaded globally first, the")
    print("# interpreter's home, and this installation's packages (pythonfmu, numpy, scipy)")
    for name, value in variables.items():
        print(f"export {name}={shlex.quote(value)}")
    return EXIT_OK
