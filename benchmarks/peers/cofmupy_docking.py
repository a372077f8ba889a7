"""One timed run of a system in CoFmuPy: `benchmarks/.venv-cofmupy/bin/python cofmupy_docking.py CONFIG STOP STEP`.

Run by benchmarks/run.py in CoFmuPy's own venv (benchmarks/peers/setup_cofmupy.sh),
never in the project's: it imports nothing of auv-cosim. CONFIG is a CoFmuPy JSON
configuration (run.py writes it from examples/docking.toml). Prints one JSON line:
the versions, the wall and CPU seconds of `Coordinator.start` (extraction,
instantiation, initialization) and of STOP/STEP calls of `Coordinator.do_step`
(every output recorded in CoFmuPy's results, its default), and the last recorded
value of each output.

CoFmuPy 1.0.0 sets every variable with setReal and reads every output with getReal
(cofmupy/wrappers.py, Fmu2Handler), so String parameters and Integer or Boolean
outputs fail as installed (/work/shared/peers.md); this driver replaces those two
methods with ones that pick the FMI call from the variable's type, and changes
nothing else.
"""

from __future__ import annotations

import json
import os
import sys
import time


def typed_calls(handler) -> None:
    """Fmu2Handler's setter and step with set<Type>/get<Type> chosen by the variable's type."""
    def call(fmu, verb: str, kind: str):
        return getattr(fmu, verb + {"Enumeration": "Integer"}.get(kind, kind))

    def set_variable(self, name: str, value) -> None:
        variable = self.var_name2attr[name]
        values = value if isinstance(value, list) else [value]
        call(self.fmu, "set", variable.type)([variable.valueReference], values)

    def step(self, current_time: float, step_size: float, input_dict: dict) -> dict:
        for name, value in input_dict.items():
            set_variable(self, name, value)
        self.fmu.doStep(currentCommunicationPoint=current_time, communicationStepSize=step_size)
        result = {}
        for name in self.get_output_names():
            variable = self.var_name2attr[name]
            result[name] = call(self.fmu, "get", variable.type)([variable.valueReference])
        return result

    handler._set_variable, handler.step = set_variable, step


def main() -> None:
    config, stop, step = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    import cofmupy
    import fmpy
    from cofmupy import Coordinator
    from cofmupy.wrappers import Fmu2Handler

    typed_calls(Fmu2Handler)
    steps = round(stop / step)
    wall, cpu = time.perf_counter(), time.process_time()
    coordinator = Coordinator()
    coordinator.start(conf_path=config)
    start_wall, start_cpu = time.perf_counter() - wall, time.process_time() - cpu
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(steps):
        coordinator.do_step(step)
    loop_wall, loop_cpu = time.perf_counter() - wall, time.process_time() - cpu
    results = coordinator.get_results()
    last = {f"{key[0]}.{key[1]}": values[-1] for key, values in results.items() if isinstance(key, tuple)}
    print(json.dumps({"cofmupy": cofmupy.__version__, "fmpy": fmpy.__version__, "steps": steps,
                      "rows": len(results["time"]), "start_wall": start_wall, "start_cpu": start_cpu,
                      "loop_wall": loop_wall, "loop_cpu": loop_cpu, "last": last}))
    sys.stdout.flush()
    os._exit(0)  # pythonfmu's finalizer can crash an exiting interpreter with FMUs loaded (docs/fmi-notes.md)


if __name__ == "__main__":
    main()
