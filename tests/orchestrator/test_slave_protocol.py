"""The slave protocol: every kind of instance the master steps has its calls and typed capabilities,
and nothing is forwarded or probed by name."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

from auv_cosim.orchestrator import load_wiring, plugins, prepare
from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.slaves.fmi2 import Instance
from auv_cosim.orchestrator.slaves.fmi3 import Instance3
from auv_cosim.orchestrator.slaves.isolation import IsolatedInstance
from auv_cosim.orchestrator.slaves.protocol import COMPLETE, Slave, StartPhase, start_phases
from auv_cosim.orchestrator.slaves.python_component import PythonInstance
from auv_cosim.orchestrator.slaves.sources import SourceInstance, read_source
from auv_cosim.orchestrator.slaves.description import Variable
from tests.support import write_wiring

KINDS = (Instance, Instance3, IsolatedInstance, PythonInstance, SourceInstance)
CALLS = [name for name, member in vars(Slave).items() if inspect.isfunction(member) and not name.startswith("_")]


def test_the_protocol_names_the_life_cycle_and_the_exchange():
    assert {"set_start", "setup", "enter_initialization", "exit_initialization", "push_inputs", "pull_outputs",
            "do_step", "last_successful_time", "get_state", "set_state", "free_state", "close"} == set(CALLS)


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.__name__)
def test_every_slave_kind_defines_every_call_with_the_protocols_parameters(kind):
    for name in CALLS:
        own = getattr(kind, name, None)
        assert callable(own), f"{kind.__name__} has no {name}"
        expected = list(inspect.signature(getattr(Slave, name)).parameters)
        assert list(inspect.signature(own).parameters) == expected, f"{kind.__name__}.{name}"


def test_an_isolated_instance_forwards_nothing_by_name():
    assert "__getattr__" not in vars(IsolatedInstance)
    assert not hasattr(IsolatedInstance, "reset")  # an Instance's pool call, not the protocol's


def test_a_source_has_typed_capabilities_and_saves_its_time_as_its_state(tmp_path):
    wiring = load_wiring(write_wiring(tmp_path / "w.toml", """
        [experiment]
        stop = 1.0
        step = 0.5
        [components.c]
        fmu = "none.fmu"
        [sources.s]
        constant = { x = 2.0 }
        """))
    info, signals = read_source(wiring.sources["s"], wiring.source)
    source = SourceInstance("s", info, signals, wiring.sources["s"], list(info.variables.values()))
    assert source.can_get_state is True and source.can_handle_variable_step is True
    source.setup(0.0, 1.0)
    saved = source.get_state()
    assert source.do_step(0.0, 0.5) is COMPLETE and source.get_state() == 0.5
    source.set_state(saved)
    assert source.get_state() == 0.0


def _variable(causality: str, initial: str | None) -> Variable:
    return Variable("v", 0, "Real", causality, "fixed" if causality != "input" else "continuous", None, "0", "",
                    initial=initial)


def test_start_values_are_set_in_the_phase_the_fmi_state_machines_allow():
    """FMI 2.0 4.2.4 / FMI 3.0 5.2: exact before and in initialization mode, approx before it,
    inputs in it, structural parameters in configuration mode."""
    both = {StartPhase.INSTANTIATED, StartPhase.INITIALIZATION}
    assert start_phases(_variable("parameter", "exact")) == both
    assert start_phases(_variable("parameter", None)) == both  # FMI's default for a parameter: exact
    assert start_phases(_variable("input", None)) == {StartPhase.INITIALIZATION}
    assert start_phases(_variable("local", "approx")) == {StartPhase.INSTANTIATED}
    assert start_phases(_variable("structuralParameter", "exact")) == {StartPhase.CONFIGURATION}


def test_the_build_hint_for_a_missing_fmu_comes_from_the_application(tmp_path):
    assert plugins.fmu_hint(tmp_path / "fmus" / "AuvPlant.fmu") == "run `auv-cosim build` first"
    assert plugins.fmu_hint(tmp_path / "fmus" / "Other.fmu") == ""
    (tmp_path / "fmus").mkdir()
    path = write_wiring(tmp_path / "w.toml", """
        [experiment]
        stop = 1.0
        step = 0.5
        [components.p]
        fmu = "fmus/AuvPlant.fmu"
        """)
    with pytest.raises(WiringError, match=r"no such FMU file \(run `auv-cosim build` first\)"):
        prepare(load_wiring(path))


def test_the_master_names_no_fmu_of_the_application():
    master = Path(inspect.getfile(plugins)).parent
    for path in master.rglob("*.py"):
        text = path.read_text()
        assert not any(name in text for name in ("AuvPlant", "AuvController", "AuvGuidance")), path
