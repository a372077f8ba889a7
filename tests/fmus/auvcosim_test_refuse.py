"""Test FMU whose fmi2ExitInitializationMode raises a Python exception with a message over two lines
when its parameter refuse is set (a parameter is set in initialization mode, so it is known only
there): pythonfmu reports that as a fatal error with its own prefix; y = t."""

from pythonfmu import DefaultExperiment

from auv_cosim.components.fmi.ports import output_port, parameter
from auv_cosim.components.fmi.slave import CoreSlave


class TestRefuse(CoreSlave):
    description = "y = t; refuses to leave initialization if refuse > 0"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=1.0, step_size=0.1)
    ports = (
        output_port("y", "s"),
        parameter("refuse", 0.0, "1", "if > 0, fmi2ExitInitializationMode raises ValueError"),
    )

    def exit_initialization_mode(self) -> None:
        if self.refuse > 0:
            raise ValueError(f"initialization refused:\nrefuse = {self.refuse:g}")
        super().exit_initialization_mode()

    def create_core(self) -> None:
        return None

    def update_outputs(self) -> None:
        self.y = self.time

    def advance(self, t: float, h: float) -> None:
        pass
