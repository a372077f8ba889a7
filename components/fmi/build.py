"""Build every FMU in `components.slaves`, or a user's CoreSlave subclass, with pythonfmu.

Each FMU bundles a copy of this whole package under a name of its own,
``auvcosim_<identifier>_<digest>``, and a one-class slave script
``<identifier>_<digest>.py``. pythonfmu imports both by module name into the
process's one interpreter, where a name stays bound to the folder it was first
imported from: two FMUs (or two builds of one FMU) sharing a name would run the
same code, and once a host such as fmpy deleted that folder, an FMU needing a
module of the package not yet imported could not load it. The identifier and
the digest of the sources in both names rule that out; two builds with the
same name have the same sources, and the same imports. A user's class
(`build_class`) is bundled the same way, its file as one more module of the
bundle, and its digest covers that file too.
"""

from __future__ import annotations

import ast
import hashlib
import importlib
import inspect
import pkgutil
import re
import shutil
import sys
import tempfile
from pathlib import Path

from . import provenance
from .digest import source_digest
from .slave import CoreSlave

PACKAGE_DIR = Path(__file__).resolve().parents[1]
_PACKAGE = __package__.rsplit(".", 1)[0]


def slave_classes() -> dict[str, type[CoreSlave]]:
    """Model identifier -> slave class, for every module in `components.slaves`."""
    found: dict[str, type[CoreSlave]] = {}
    package = importlib.import_module(f"{_PACKAGE}.slaves")
    for info in pkgutil.iter_modules(package.__path__):
        module = importlib.import_module(f"{_PACKAGE}.slaves.{info.name}")
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if issubclass(cls, CoreSlave) and cls is not CoreSlave and cls.__module__ == module.__name__:
                found[cls.__name__] = cls
    return found


_SHIM = '''"""pythonfmu entry point of {identifier}; the code lives in {bundle}/."""

from {bundle}.{module} import {identifier} as _Slave


class {identifier}(_Slave):
    """Defined here rather than imported: pythonfmu looks for the slave class in this script."""
'''


def build(out_dir: Path, identifiers: list[str] | None = None) -> list[Path]:
    """Build the named FMUs (default: all) into out_dir, e.g. fmus/AuvPlant.fmu."""
    classes = slave_classes()
    identifiers = identifiers or sorted(classes)
    unknown = [name for name in identifiers if name not in classes]
    if unknown:
        raise ValueError(f"unknown FMU {', '.join(unknown)}; known: {', '.join(sorted(classes))}")
    digest = source_digest(PACKAGE_DIR)
    return _build_fmus(out_dir, digest, [
        (identifier, classes[identifier].__module__.removeprefix(f"{_PACKAGE}."), None,  # e.g. slaves.plant
         classes[identifier].built_files())
        for identifier in identifiers])


def build_class(source: Path, cls: type, out_dir: Path) -> Path:
    """Build a user's CoreSlave subclass, defined in the Python file `source`, into out_dir/<Class>.fmu.

    The bundle holds this package and a copy of that file as its module ``user_<stem>``, whose
    imports of auv_cosim.components point at the bundle (the other tool has no auv_cosim); the
    digest in the names covers both, so each build of each class has names of its own."""
    if not (isinstance(cls, type) and issubclass(cls, CoreSlave)):
        raise ValueError(f"{source}: {getattr(cls, '__name__', cls)} is no CoreSlave subclass; derive it from "
                         "auv_cosim.components.fmi.slave.CoreSlave (docs/python-components.md)")
    text = source.read_text(encoding="utf-8")
    digest = hashlib.sha256(f"{source_digest(PACKAGE_DIR)}:{cls.__name__}:{text}".encode()).hexdigest()[:10]
    module = f"user_{source.stem}"
    return _build_fmus(out_dir, digest, [(cls.__name__, module, (source, text), cls.built_files())])[0]


def _build_fmus(out_dir: Path, digest: str,
                models: list[tuple[str, str, tuple[Path, str] | None, dict[str, str]]]) -> list[Path]:
    """Each (identifier, module in the bundle, user file and its text or None, the class's built_files)
    as out_dir/<identifier>.fmu."""
    from pythonfmu import FmuBuilder

    out_dir.mkdir(parents=True, exist_ok=True)
    built = []
    with tempfile.TemporaryDirectory(prefix="auvcosim_build_") as tmp:
        stage = Path(tmp)
        try:
            for identifier, module_path, user, files in models:
                bundle_name = f"auvcosim_{identifier.lower()}_{digest}"
                bundle = stage / bundle_name
                shutil.copytree(PACKAGE_DIR, bundle, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
                provenance.record(bundle, PACKAGE_DIR, source_digest(PACKAGE_DIR))
                if user is not None:
                    (bundle / f"{module_path}.py").write_text(bundled_source(*user, bundle_name), encoding="utf-8")
                for relative, text in files.items():
                    (bundle / relative).write_text(text, encoding="utf-8")
                script = stage / f"{identifier.lower()}_{digest}.py"
                script.write_text(_SHIM.format(identifier=identifier, bundle=bundle_name, module=module_path))
                built.append(FmuBuilder.build_FMU(script, dest=out_dir / f"{identifier}.fmu", project_files=[bundle]))
        finally:
            _forget(stage, digest)
    return built


_OURS = "auv_cosim.components"
_OUR_NAME = re.compile(r"\bauv_cosim\s*\.\s*components\b")


def bundled_source(source: Path, text: str, bundle: str) -> str:
    """The user's file with its imports of auv_cosim.components (``from auv_cosim.components.X import
    ...`` or ``import auv_cosim.components.X as Y``) pointed at the bundle, lines kept; ValueError for
    an import of auv_cosim the bundle cannot serve."""
    lines = text.splitlines(keepends=True)
    for node in ast.walk(ast.parse(text, str(source))):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [alias.name for alias in node.names if alias.asname is None and alias.name.startswith(_OURS)]
            if names:
                raise ValueError(f"{source}:{node.lineno}: write `import {names[0]} as NAME`: the FMU bundles "
                                 f"{_OURS} under a name of its own")
            names = [alias.name for alias in node.names]
        else:
            continue
        for name in names:
            if name == "auv_cosim" or name.startswith("auv_cosim.") and not (name + ".").startswith(_OURS + "."):
                raise ValueError(f"{source}:{node.lineno}: the FMU bundles {_OURS} only, not {name}; "
                                 f"import from {_OURS}.fmi (docs/python-components.md)")
        if any(name.startswith(_OURS) for name in names):
            for i in range(node.lineno - 1, node.end_lineno):
                lines[i] = _OUR_NAME.sub(bundle, lines[i])
    return "".join(lines)


def _forget(stage: Path, digest: str) -> None:
    """Undo pythonfmu's import side effects, so that FMUs loaded later in this
    process import their own bundled copy rather than the build stage's."""
    sys.path[:] = [entry for entry in sys.path if Path(entry) != stage]
    for name in [name for name in sys.modules if digest in name]:
        del sys.modules[name]
