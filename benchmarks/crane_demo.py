"""libcosim's OSP crane demo (CraneController + KnuckleBoomCrane, 20-sim FMUs) in auv-cosim and in
libcosim, from the same SSP: a manual check, since the FMUs are libcosim's test data, not ours.

    python benchmarks/crane_demo.py LIBCOSIM_CHECKOUT/tests/data/ssp/demo/demo.ssp [--stop 1.0]

libcosim reads every output right after the step (our `exchange = "delayed"`) and sets the SSP's
ParameterBindings in initialization mode; one of the two FMUs honours `mt0_init` only there. The
script runs the archive in libcosim (libcosimpy, our test extra) and in auv-cosim with the delayed
exchange, and prints, for every connected variable, the largest difference over the run and the
values at the start and the end. Nothing is written outside a temporary folder.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.interop.masters import run_libcosim  # noqa: E402

NAMES = [f"KnuckleBoomCrane.{v}[{i}]" for v in ("Act_Limits", "p_Crane.f") for i in (1, 2, 3)] + [
    f"CraneController.p_Crane.e[{i}]" for i in (1, 2, 3)]
DELAYED = """            <ssc:Annotation type="org.auv-cosim">
                <auv:Settings xmlns:auv="urn:auv-cosim:ssp-annotation:1" version="1" exchange="delayed"
                              stepSize="1e-4"/>
            </ssc:Annotation>
"""


def ours(ssp: Path, stop: float, tmp: Path) -> pd.DataFrame:
    """auv-cosim on the same archive, with libcosim's convention added as our annotation."""
    from auv_cosim.orchestrator import run
    from auv_cosim.orchestrator.ssp import load_ssp

    unpacked = tmp / "ssp"
    with zipfile.ZipFile(ssp) as archive:
        archive.extractall(unpacked)
    ssd = unpacked / "SystemStructure.ssd"
    text = ssd.read_text().replace("../../fmi2/", "")
    ssd.write_text(text.replace("        <ssd:Annotations>\n", "        <ssd:Annotations>\n" + DELAYED, 1))
    wiring = load_ssp(ssd, tmp / "work", None, stop)
    result = run(wiring, tmp / "out", say=lambda text: None)
    assert result.ok, result.message
    return pd.read_csv(result.csv)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("ssp", type=Path, help="libcosim's tests/data/ssp/demo/demo.ssp")
    parser.add_argument("--stop", type=float, default=1.0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="auvcosim_crane_") as tmp:
        mine = ours(args.ssp, args.stop, Path(tmp))
        theirs = run_libcosim(args.ssp, NAMES, args.stop, 1e-4)
    print(f"{'variable':34s} {'max |difference|':>16s} {'auv-cosim at 0 / end':>28s} {'libcosim at 0 / end':>28s}")
    for name in NAMES:
        a, b = mine[name].to_numpy(), theirs[name]
        n = min(len(a), len(b))
        print(f"{name:34s} {np.max(np.abs(a[:n] - b[:n])):16.3g} {a[0]:13.6g} / {a[n - 1]:<13.6g} "
              f"{b[0]:13.6g} / {b[n - 1]:<13.6g}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
