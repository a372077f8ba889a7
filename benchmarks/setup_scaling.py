"""Set-up cost against the number of variables: `python benchmarks/setup_scaling.py [N ...]`.

A Python component with N Real outputs (written into a temporary folder), every output logged,
run for one step: the CPU seconds of `run` (reading the interface, checking the wiring, building
the ports, instantiating, initializing, the first rows), which must grow linearly with N (the
target: 20,000 outputs in at most 2 s of our own set-up). Default N: 2,000 and 20,000. Most of
the time goes to pythonfmu building and fmpy parsing the component's modelDescription, which a
compiled FMU does not have twice; the ratio per output is what this measures.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import textwrap
import time
from pathlib import Path

from auv_cosim.orchestrator import load_wiring, run

COMPONENT = '''
import os

from pythonfmu import Fmi2Causality, Fmi2Slave, Real


class Wide(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for i in range(int(os.environ["SETUP_SCALING_N"])):  # read per instance: the module is imported once
            setattr(self, f"y{i}", float(i))
            self.register_variable(Real(f"y{i}", causality=Fmi2Causality.output))

    def do_step(self, t, h):
        return True
'''


def set_up(n: int, folder: Path) -> float:
    """CPU seconds of a one-step run of the component with n outputs."""
    (folder / "wide.py").write_text(COMPONENT)
    wiring = folder / "w.toml"
    wiring.write_text(textwrap.dedent("""
        [experiment]
        stop = 0.1
        step = 0.1
        [components.c]
        python = "wide.py:Wide"
        """))
    os.environ["SETUP_SCALING_N"] = str(n)
    start = time.process_time()
    result = run(load_wiring(wiring), folder / f"out{n}", say=lambda _: None)
    seconds = time.process_time() - start
    assert result.status == "completed", result.message
    return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("n", nargs="*", type=int, default=[2000, 20000])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.n:
            seconds = set_up(n, Path(tmp))
            print(f"{n:7d} outputs: {seconds:.2f} s CPU, {seconds / n * 1e6:.0f} us per output")


if __name__ == "__main__":
    main()
