"""Wiring files: good ones resolve, and each class of bad input gets its own clear message."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest

from auv_cosim.orchestrator import load_wiring, prepare, with_overrides
from auv_cosim.orchestrator.errors import WiringError
from tests.support import write_wiring


def system_text(fmus: dict[str, Path], connections: str = '["int.y -> gain.u", "gain.y -> int.u"]',
                experiment: str = "", extra: str = "") -> str:
    return f"""
        connections = {connections}
        [experiment]
        stop = 1.0
        step = 0.1
        {experiment}
        [components.int]
        fmu = "{fmus['auvcosim_test_integrator']}"
        [components.gain]
        fmu = "{fmus['auvcosim_test_gain']}"
        parameters = {{ k = 2 }}
        {extra}
        """


def resolve_text(tmp_path: Path, text: str):
    return prepare(load_wiring(write_wiring(tmp_path / "w.toml", text)))


def error_of(tmp_path: Path, text: str) -> str:
    with pytest.raises(WiringError) as caught:
        resolve_text(tmp_path, text)
    message = str(caught.value)
    assert "\n" not in message
    assert str(tmp_path / "w.toml") in message or "command line" in message
    return message


def test_good_file_resolves_with_typed_parameters_and_default_log(test_fmus, tmp_path):
    system = resolve_text(tmp_path, system_text(test_fmus))
    assert [(l.source, l.output.name, l.target, l.input.name) for l in system.links] == [
        ("int", "y", "gain", "u"), ("gain", "y", "int", "u")]
    assert system.starts["gain"][0][1] == 2.0 and isinstance(system.starts["gain"][0][1], float)
    assert [f"{c}.{v.name}" for c, v in system.logged] == ["int.y", "int.reached", "gain.y"]
    assert system.warnings == []


def test_a_wiring_path_may_be_given_as_text(test_fmus, tmp_path):
    path = write_wiring(tmp_path / "w.toml", system_text(test_fmus))
    assert load_wiring(str(path)) == load_wiring(path)


def test_bulk_connections_expand_to_same_named_variables(test_fmus, tmp_path):
    text = system_text(test_fmus, connections='[{ from = "int", to = "gain", variables = ["u", "y"] }]')
    wiring = load_wiring(write_wiring(tmp_path / "w.toml", text))
    assert [(c.source, c.target, c.key) for c in wiring.connections] == [
        ("int.u", "gain.u", "connections[0]"), ("int.y", "gain.y", "connections[0]")]
    assert "connections[0]: int.u is input, not an output" in error_of(tmp_path, text)


def test_unconnected_inputs_give_one_warning(test_fmus, tmp_path):
    system = resolve_text(tmp_path, system_text(test_fmus, connections="[]"))
    assert system.warnings == ["2 input(s) not connected, kept at their start values: int.u, gain.u"]


def test_inputs_given_a_value_in_parameters_are_not_reported_unconnected(test_fmus, tmp_path):
    text = system_text(test_fmus, connections="[]").replace("parameters = { k = 2 }", "parameters = { k = 2, u = 0.5 }")
    assert resolve_text(tmp_path, text).warnings == ["1 input(s) not connected, kept at their start values: int.u"]


@pytest.mark.parametrize("text, expected", [
    ("[experiment\nstop = 1", "not valid TOML: "),
    ("[experimnt]\nstop = 1", "experimnt: unknown key (did you mean 'experiment'?)"),
    ("[experiment]\nstep = 0.1\n[components.a]\nfmu='x.fmu'", "experiment.stop: missing"),
    ("[experiment]\nstop = 1\nstep = -0.1\n[components.a]\nfmu='x.fmu'", "step must be > 0"),
    ("[experiment]\nstop = 1\nstep = 0.1\nalgorithm = 'gauss_seidel'\n[components.a]\nfmu='x.fmu'",
     "experiment.algorithm: 'gauss_seidel' is not one of jacobi, gauss-seidel (did you mean 'gauss-seidel'?)"),
    ("[experiment]\nstop = 1\nstep = 0.1\n[components.a]\nfmu='x.fmu'\nconnections = []",
     "components.a.connections: unknown key (in TOML a key after the [components.a] header belongs to that table"),
    ("[experiment]\nstop = 1\nstep = 0.1\n[components.a]\nfmu = 'nowhere/x.fmu'",
     "components.a.fmu: "),
    ("[experiment]\nstop = 1\nstep = 0.1\n[components.'a.b']\nfmu='x.fmu'", "component names must be identifiers"),
    ("connections = ['a.y => b.u']\n[experiment]\nstop = 1\nstep = 0.1\n[components.a]\nfmu='x.fmu'",
     "connections[0]: cannot read 'a.y => b.u'"),
])
def test_shape_errors_name_the_key(tmp_path, text, expected):
    assert expected in error_of(tmp_path, text)


def test_missing_fmu_names_the_file(tmp_path):
    message = error_of(tmp_path, "[experiment]\nstop = 1\nstep = 0.1\n[components.a]\nfmu = 'nowhere/x.fmu'")
    assert "no such FMU file" in message and "nowhere/x.fmu" in message


@pytest.mark.parametrize("connections, expected", [
    ('["int.y -> gian.u"]', "connections[0] to: unknown component 'gian' (did you mean 'gain'?)"),
    ('["int.yy -> gain.u"]', "has no variable 'yy' (did you mean 'y'?)"),
    ('["int.u -> gain.u"]', "connections[0]: int.u is input, not an output"),
    ('["int.y -> gain.y"]', "connections[0]: gain.y is output, not an input"),
    ('["int.y -> gain.u", "gain.y -> gain.u"]', "gain.u already has a source (connections[0])"),
    ('["int.reached -> gain.u"]', "type mismatch: int.reached is Boolean, gain.u is Real"),
    ('["int.y -> gain.k"]', "gain.k is parameter, not an input"),
    ('[{ from = "int.y", to = "gain.u", gain = 2.0, convert = true }]', "either convert = true or an explicit gain"),
])
def test_connection_errors(test_fmus, tmp_path, connections, expected):
    assert expected in error_of(tmp_path, system_text(test_fmus, connections))


def test_unit_mismatch_and_explicit_conversion(test_fmus, tmp_path):
    base = f"""
        [experiment]
        stop = 1.0
        step = 0.1
        [components.rad]
        fmu = "{test_fmus['CGainRad']}"
        [components.deg]
        fmu = "{test_fmus['CGainDeg']}"
        [components.plain]
        fmu = "{test_fmus['CGain']}"
        """
    message = error_of(tmp_path, 'connections = ["rad.y -> deg.u"]' + base)
    assert "unit mismatch: rad.y is [rad], deg.u is [deg] (set convert = true to convert" in message
    message = error_of(tmp_path, 'connections = ["plain.y -> deg.u"]' + base)
    assert "unit mismatch: plain.y is [1], deg.u is [deg] (these quantities differ" in message
    message = error_of(tmp_path, 'connections = [{ from = "plain.y", to = "deg.u", convert = true }]' + base)
    assert "cannot convert [1] to [deg]" in message
    system = resolve_text(tmp_path, 'connections = [{ from = "rad.y", to = "deg.u", convert = true }]' + base)
    assert system.links[0].gain == pytest.approx(180 / math.pi)


def test_an_algebraic_loop_is_found_with_its_cycle_for_the_master_to_solve(test_fmus, tmp_path):
    text = system_text(test_fmus, '["gain.y -> other.u", "other.y -> gain.u"]',
                       extra=f'[components.other]\nfmu = "{test_fmus["CGain"]}"')
    assert resolve_text(tmp_path, text).loops in (["gain.y -> other.u -> other.y -> gain.u -> gain.y"],
                                                  ["other.y -> gain.u -> gain.y -> other.u -> other.y"])


def test_loop_through_a_state_is_not_algebraic(test_fmus, tmp_path):
    assert resolve_text(tmp_path, system_text(test_fmus)).exchange_order == ["int", "gain"]


@pytest.mark.parametrize("experiment, extra, expected", [
    ('stop_when = "int.y"', "", "experiment.stop_when: int.y must be a Boolean output, it is a Real output"),
    ('stop_when = "int.done"', "", "has no variable 'done'"),
    ('fail_when = "gain.u"', "", "experiment.fail_when: gain.u must be a Boolean output, it is a Real input"),
    ('algorithm = "gauss-seidel"\norder = ["int"]', "", "experiment.order: must list every component exactly once; missing gain"),
    ('order = ["int", "gain"]', "", "an explicit order only applies to algorithm = \"gauss-seidel\""),
    ('algorithm = "gauss-seidel"\nexchange = "delayed"', "",
     "experiment.exchange: the delayed exchange only applies to algorithm = \"jacobi\""),
    ('initialization = "no"', "", "experiment.initialization: 'no' is not one of exchange, none (did you mean 'none'?)"),
    ("", '[[events]]\ntime = 0.5\nset = { "gain.u" = 1.0 }',
     "events[0].set.gain.u: gain.u is connected, so the connection would overwrite it"),
    ("", '[[events]]\ntime = 5.0\nset = { "int.u" = 1.0 }', "events[0].time: 5 s lies outside the experiment"),
    ("", '[[events]]\ntime = 0.5\nset = { "gain.k" = 1.0 }', "events[0].set.gain.k: gain.k is a fixed parameter"),
    ("", '[output]\nlog = ["int.zz"]', "output.log[0]: 'int.zz' matches no input or output"),
    ("", '[output]\nlog = ["plant.*"]', "output.log[0]: no component matches 'plant'"),
])
def test_experiment_event_and_output_errors(test_fmus, tmp_path, experiment, extra, expected):
    assert expected in error_of(tmp_path, system_text(test_fmus, experiment=experiment, extra=extra))


def test_parameter_errors_suggest_close_names(test_fmus, tmp_path):
    text = system_text(test_fmus).replace("parameters = { k = 2 }", "parameters = { kk = 2 }")
    assert "components.gain.parameters.kk: gain (TestGain.fmu) has no parameter 'kk' (did you mean 'k'?)" in \
        error_of(tmp_path, text)
    text = system_text(test_fmus).replace("parameters = { k = 2 }", "parameters = { y = 2 }")
    assert "components.gain.parameters.y: y is output, not a parameter or input" in error_of(tmp_path, text)
    text = system_text(test_fmus).replace("parameters = { k = 2 }", 'parameters = { k = "fast" }')
    assert "components.gain.parameters.k: 'fast' is not a valid Real for k" in error_of(tmp_path, text)


def test_command_line_overrides(test_fmus, tmp_path):
    wiring = load_wiring(write_wiring(tmp_path / "w.toml", system_text(test_fmus)))
    changed = with_overrides(wiring, stop=5.0, step=0.5, settings=["gain.k=3.5"])
    assert (changed.experiment.stop, changed.experiment.step) == (5.0, 0.5)
    assert prepare(changed).starts["gain"][0][1] == 3.5
    with pytest.raises(WiringError, match="--set gain.k: expected COMPONENT.NAME=VALUE"):
        with_overrides(wiring, settings=["gain.k"])
    with pytest.raises(WiringError, match="unknown component 'gian' \\(did you mean 'gain'\\?\\)"):
        with_overrides(wiring, settings=["gian.k=1"])
    late = replace(wiring, experiment=replace(wiring.experiment, start=1.0, stop=2.0))
    with pytest.raises(WiringError, match="stop \\(0\\.5\\) must be after start \\(1\\)"):
        with_overrides(late, stop=0.5)
    with pytest.raises(WiringError, match="'abc' is not a valid Real for k"):
        prepare(with_overrides(wiring, settings=["gain.k=abc"]))
