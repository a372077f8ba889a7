"""The slave protocol: what the master asks of every kind of instance it steps.

An FMI 2.0 instance (fmi2.py), an FMI 3.0 instance (fmi3.py), an instance in
a worker process (isolation.py), a Python component (python_component.py)
and a signal source (sources.py) all implement `Slave`; the master's core
(orchestrator/core/) knows them only through it. What an instance can do is
in typed attributes (`can_get_state`, `can_handle_variable_step`), read from
its model description, never probed for.

The life cycle follows the FMI 2.0 co-simulation state machine (section
4.2.4; FMI 3.0 likewise, section 5.2): instantiated (the constructor), start
values of each phase (`start_phase`), `setup`, `enter_initialization`,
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
    INSTANTIATED = "instantiated"  # initial = "approx": before initialization mode only
    INITIALIZATION = "initialization"  # initial = "exact" and inputs: in initialization mode


def start_phase(variable: Variable) -> StartPhase:
    """The phase in which the master sets this variable's start value. libcosim sets every start
    value in initialization mode; the standard allows that for inputs and initial = "exact"
    (every FMI 2.0 parameter), and requires an "approx" value to be set before it."""
    if variable.causality == "structuralParameter":
        return StartPhase.CONFIGURATION
    if variable.causality != "input" and variable.initial == "approx":
        return StartPhase.INSTANTIATED
    return StartPhase.INITIALIZATION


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
        """Set one start value, in the phase `start_phase` gives for the variable."""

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
