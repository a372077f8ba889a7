"""The slave protocol: what the master asks of every kind of instance it steps.

An FMI 2.0 instance (fmi2.py), an FMI 3.0 instance (fmi3.py), an instance in
a worker process (isolation.py), a Python component (python_component.py)
and a signal source (sources.py) all implement `Slave`; the master's core
(orchestrator/core/) knows them only through it. What an instance can do is
in typed attributes (`can_get_state`, `can_handle_variable_step`), read from
its model description, never probed for.

The life cycle follows the FMI 2.0 co-simulation state machine (section
4.2.4; FMI 3.0 likewise, section 5.2): instantiated (the constructor), start
values of each phase (`start_phases`), `setup`, `enter_initialization`,
`exit_initialization`, then `push_inputs` / `do_step` / `pull_outputs` at
every communication point, and `close`.
"""

from __future__ import annotations

from enum import Enum
from typing import Any, Protocol

from .description import FmuInfo, Variable


class StepResult(Enum):
    """How a step ended, when it did not fail (a failure raises SimulationError)."""

    COMPLETE = "complete"  # fmi2OK or fmi2Warning: the instance reached t + h
    TERMINATE = "terminate"  # the instance asks to end the simulation (fmi2Discard + fmi2Terminated,
    # fmi3DoStep's terminateSimulation, a Python component's do_step returning False)


COMPLETE, TERMINATE = StepResult.COMPLETE, StepResult.TERMINATE


class StartPhase(Enum):
    """When a start value may be set (FMI 2.0 section 4.2.4's state table; FMI 3.0 section 5.2)."""

    CONFIGURATION = "configuration"  # FMI 3.0 structural parameters: in configuration mode
    INSTANTIATED = "instantiated"  # before initialization mode: initial = "approx" or "exact"
    INITIALIZATION = "initialization"  # in initialization mode: initial = "exact" and inputs


def start_phases(variable: Variable) -> frozenset[StartPhase]:
    """The phases in which the master sets this variable's start value: every phase the standard
    allows for it. initial = "exact" (every FMI 2.0 parameter) may be set before and in
    initialization mode, and is set in both: some FMUs read a parameter in fmi2SetupExperiment,
    others (a 20-sim FMU) only in initialization mode, where libcosim sets every start value;
    "approx" only before it, inputs only in it, structural parameters in configuration mode."""
    if variable.causality == "structuralParameter":
        return _CONFIGURATION
    if variable.causality == "input":
        return _INITIALIZATION
    return _INSTANTIATED if variable.initial == "approx" else _BOTH


_CONFIGURATION = frozenset({StartPhase.CONFIGURATION})
_INSTANTIATED = frozenset({StartPhase.INSTANTIATED})
_INITIALIZATION = frozenset({StartPhase.INITIALIZATION})
_BOTH = _INSTANTIATED | _INITIALIZATION


class Buffers(Protocol):
    """The values one instance exchanges of one kind, in place (buffers.py)."""

    names: list[str]
    slots: dict[str, int]  # name -> index in names and values
    size: int
    values: Any


class Slave(Protocol):
    """One running instance, as the master steps it."""

    name: str
    info: FmuInfo
    inputs: dict[str, Buffers]  # by kind (Real, Integer, Boolean, String, Enumeration): the values set
    outputs: dict[str, Buffers]  # by kind: the values read
    feedthrough: bool  # set by the master: an output depends directly on a connected input
    failed_fatally: bool  # after fmi2Fatal or a dead worker: no further call is allowed
    messages: list[tuple[int, str]]  # (FMI status, text) as the instance logged them
    can_get_state: bool  # fmi2GetFMUstate/SetFMUstate/FreeFMUstate work
    can_handle_variable_step: bool  # canHandleVariableCommunicationStepSize

    def set_start(self, variable: Variable, value: Any) -> None:
        """Set one start value, in a phase `start_phases` gives for the variable."""

    def setup(self, start: float, stop: float) -> None:
        """The experiment's start and stop time (fmi2SetupExperiment)."""

    def enter_initialization(self) -> None:
        """fmi2EnterInitializationMode."""

    def exit_initialization(self) -> None:
        """fmi2ExitInitializationMode."""

    def push_inputs(self) -> None:
        """Set every input buffer's values in the instance."""

    def pull_outputs(self) -> None:
        """Read every output of the instance into its buffers."""

    def do_step(self, t: float, h: float) -> StepResult:
        """Step from t to t + h; raises SimulationError if the step fails."""

    def last_successful_time(self) -> float | None:
        """Where an instance that asked to terminate stopped, if it says (fmi2LastSuccessfulTime)."""

    def get_state(self) -> Any:
        """A saved state (only if can_get_state)."""

    def set_state(self, saved: Any) -> None:
        """Go back to a saved state."""

    def free_state(self, saved: Any) -> None:
        """Free a saved state."""

    def close(self) -> None:
        """Terminate and free the instance; never raises."""
