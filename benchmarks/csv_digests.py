"""SHA-256 of the results.csv of every single-run example, and of a few variants
that exercise the master's modes (Gauss-Seidel, delayed exchange, no initial
exchange, output.interval, isolation), for checking that a change to the
execution core leaves every result byte-identical.

    python benchmarks/csv_digests.py > before.txt   # on the old code
    python benchmarks/csv_digests.py > after.txt    # on the new code
    diff before.txt after.txt

Each run goes into a temporary folder; nothing is written elsewhere.
"""

from __future__ import annotations

import hashlib
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ["docking.toml", "currents.toml", "turning_circle.toml", "my_controller.toml",
            "controller/depth_step.toml", "controller/depth_step_noise.toml",
            "controller/heading_step.toml", "controller/heading_step_noise.toml"]
# The docking mission cut at 300 s, under each mode of the master: (label, [experiment] lines, CLI arguments)
VARIANTS = [
    ("jacobi", "", []),
    ("gauss-seidel", 'algorithm = "gauss-seidel"', []),
    ("delayed", 'exchange = "delayed"', []),
    ("delayed, no initial exchange", 'exchange = "delayed"\ninitialization = "none"', []),
    ("no initial exchange", 'initialization = "none"', []),
    ("iterative coupling", 'coupling = "iterative"', []),
    ("isolated", "", ["--isolate"]),
]


def variant(tmp: Path, label: str, lines: str) -> Path:
    """examples/docking.toml with these [experiment] lines, a 300 s stop and absolute FMU paths."""
    text = (ROOT / "examples" / "docking.toml").read_text()
    text = text.replace('algorithm = "jacobi"', lines).replace("stop = 1200.0", "stop = 300.0")
    text = text.replace('"../fmus/', f'"{ROOT}/fmus/')
    path = tmp / f"{label.replace(' ', '_').replace(',', '')}.toml"
    path.write_text(text)
    return path


def run(wiring: str, args: list[str], out: Path) -> str:
    """The digest of the CSV that `auv-cosim run` writes for this wiring (a path in examples/, or absolute)."""
    command = [sys.executable, "-m", "auv_cosim.orchestrator", "-q", "run", str(ROOT / "examples" / wiring),
               "--no-plots", "-o", str(out), *args]
    done = subprocess.run(command, capture_output=True, text=True, cwd=ROOT)
    csv = out / "results.csv"
    digest = hashlib.sha256(csv.read_bytes()).hexdigest() if csv.is_file() else "no-csv"
    return f"{digest}  exit={done.returncode}"


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for i, wiring in enumerate(EXAMPLES):
            print(f"{wiring:40s} {run(wiring, [], Path(tmp) / str(i))}", flush=True)
        for i, (label, lines, args) in enumerate(VARIANTS):
            wiring = variant(Path(tmp), label, lines)
            print(f"{'docking 300 s, ' + label:40s} {run(str(wiring), args, Path(tmp) / f'v{i}')}", flush=True)


if __name__ == "__main__":
    main()
