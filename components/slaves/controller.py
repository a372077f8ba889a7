"""AuvController FMU: sliding-mode, super-twisting, SDRE and SDRE-HOSMC autopilots (thesis chapter 3)
with the surge-speed and pitch loops of chapter 5.

The fins and the shaft speed depend directly on the inputs at the same time
point (the laws are static in the measured state, plus integrator states
advanced by doStep), so each output lists the inputs it reads.
"""

from __future__ import annotations

from operator import attrgetter

from pythonfmu import DefaultExperiment

from ..controller.controller import AuvController as ControllerCore, default_designs
from ..controller.design import PLACED_GAINS, placed_gains_json
from ..controller.parameters import ControllerInputs, ControllerParameters

from ..fmi.ports import input_port, output_port, parameter
from ..fmi.slave import CoreSlave

_D = ControllerParameters()
_STATE = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z")
_INPUT_UNITS = {"u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s", "phi": "rad",
                "theta": "rad", "psi": "rad", "z": "m", "psi_d": "rad", "theta_d": "rad", "z_d": "m",
                "u_d": "m/s", "r_d": "rad/s", "q_d": "rad/s", "u_d_dot": "m/s2"}
_INPUT_TEXT = {"psi": "heading (any winding: errors are wrapped)", "z": "depth, positive down",
               "psi_d": "desired heading", "theta_d": "desired pitch (depth_mode pitch)",
               "z_d": "desired depth (depth_mode depth)", "u_d": "desired surge speed",
               "r_d": "desired yaw rate (feed-forward), optional", "q_d": "desired pitch rate (feed-forward), optional",
               "u_d_dot": "desired surge acceleration (feed-forward, eq. 5.9), optional"}
# vector parameters become one FMU parameter per element: heading_pole1, heading_Q2, ...
_VECTORS = {"heading_poles": ("pole", "1/s"), "depth_poles": ("pole", "1/s"), "pitch_poles": ("pole", "1/s"),
            "heading_Q": ("Q", "1"), "depth_Q": ("Q", "1"), "pitch_Q": ("Q", "1")}
_SCALARS = {
    "heading_law": (None, "smc, hosmc, sdre, sdre_hosmc, hosmc_3_44b (eq. 3.44b as printed), sdre_hosmc_3_44b "
                          "(SDRE with eq. 3.44b), hosmc_3_43, sdre_hosmc_3_43 (eq. 3.43 of order sliding_order), "
                          "smc_5_9 (SMC on eq. 5.9's heading command) or smc_5_9_fin (eq. 5.9 read as a fin law)"),
    "depth_law": (None, "smc, hosmc, sdre, sdre_hosmc, hosmc_3_44b (eq. 3.44b as printed), sdre_hosmc_3_44b "
                        "(SDRE with eq. 3.44b), hosmc_3_43, sdre_hosmc_3_43 (eq. 3.43 of order sliding_order), "
                        "smc_5_9 (SMC on eq. 5.9's pitch command) or smc_5_9_fin (eq. 5.9 read as a fin law); both "
                        "5.9 laws need depth_mode pitch"),
    "sliding_order": ("1", "order n of the sliding mode of eq. 3.43 (2, 3 or 4), laws hosmc_3_43 and sdre_hosmc_3_43"),
    "switching": (None, "switching function of SMC: sign, sat or tanh (eqs. 3.13-3.15)"),
    "depth_mode": (None, "depth: track z_d; pitch: track theta_d (eq. 5.9)"),
    "u0": ("m/s", "design speed of the linear models (eqs. 3.33-3.34)"),
    **{f"{loop}_{gain}": (unit, f"{text} of the {loop} loop")
       for loop in ("heading", "depth", "pitch")
       for gain, unit, text in (("K_sigma", "rad", "switching gain K_sigma, eqs. 3.13-3.15"),
                                ("Phi", "1", "boundary layer Phi, eqs. 3.14-3.15"),
                                ("sta_lambda", "1", "super-twisting gain lambda"),
                                ("sta_W", "1", "super-twisting gain W"),
                                ("R", "1", "SDRE control weight Q_u, eq. 3.45"))},
    **{f"{loop}_{gain}_5_9": (unit, f"{text} of eq. 5.9")
       for loop, symbol in (("heading", "psi"), ("pitch", "theta"))
       for gain, unit, text in (("k", "s/m", f"k_{symbol} (0 drops the u sin(theta) term)"),
                                ("Phi", "rad", f"boundary layer Phi_{symbol} (= k_sigma_{symbol} of smc_5_9)"))},
    "surge_kp": ("1", "surge speed feedback gain"),
    "surge_ki": ("1/s", "surge speed integral gain"),
    "rudder_limit": ("rad", "rudder saturation"),
    "stern_limit": ("rad", "stern-plane saturation"),
    "n_max": ("rpm", "shaft speed saturation"),
    "sample_time": ("s", "step assumed by the super-twisting discretisation before the first doStep"),
}


_READ_INPUTS = attrgetter(*ControllerInputs._fields)


def _elements(name: str) -> list[str]:
    stem = name.rsplit("_", 1)[0]
    short, _ = _VECTORS[name]
    return [f"{stem}_{short}{i + 1}" for i in range(len(getattr(_D, name)))]


class AuvController(CoreSlave):
    description = ("Heading, depth/pitch and surge autopilots: SMC, HOSMC, SDRE, SDRE-HOSMC and the thesis's "
                   "eqs. 3.44b and 5.9; see docs/controller.md")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=100.0, step_size=0.05)
    ports = (
        *(input_port(name, _INPUT_UNITS[name], 0.0, _INPUT_TEXT.get(name, f"plant output {name}"))
          for name in ControllerInputs._fields),
        output_port("delta_r", "rad", "rudder command, saturated", depends_on=(*_STATE, "psi_d", "r_d")),
        output_port("delta_s", "rad", "stern-plane command, saturated",
                    depends_on=(*_STATE, "z_d", "theta_d", "q_d")),
        output_port("n", "rpm", "shaft speed command, saturated", depends_on=("u", "u_d", "u_d_dot")),
        *(parameter(element, float(value), _VECTORS[name][1], f"{name}[{i}]")
          for name in _VECTORS for i, (element, value) in enumerate(zip(_elements(name), getattr(_D, name)))),
        *(parameter(name, getattr(_D, name), unit, text) for name, (unit, text) in _SCALARS.items()),
    )

    @classmethod
    def built_files(cls) -> dict[str, str]:
        return {f"controller/{PLACED_GAINS.name}": placed_gains_json(default_designs())}

    def create_core(self) -> ControllerCore:
        vectors = {name: tuple(getattr(self, element) for element in _elements(name)) for name in _VECTORS}
        return ControllerCore(ControllerParameters(**vectors, **{name: getattr(self, name) for name in _SCALARS}))

    def _inputs(self) -> ControllerInputs:
        return ControllerInputs._make(_READ_INPUTS(self))

    def update_outputs(self) -> None:
        self.delta_r, self.delta_s, self.n = self.core.outputs(self._inputs())

    def advance(self, t: float, h: float) -> None:
        self.core.advance(t, h, self._inputs())
