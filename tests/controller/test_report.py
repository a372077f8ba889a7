"""Tables and figures from run DataFrames: our numbers beside the thesis's, PNGs written."""

import pandas as pd
import pytest

from auv_cosim.components.controller.figures import plot_coefficient_bars, plot_responses, plot_rms_bars
from auv_cosim.components.controller.study import Case, metrics_table, run_cases
from auv_cosim.components.controller.table import case_table, coefficient_table, cost_table, gains_table


@pytest.fixture(scope="module")
def short_runs():
    cases = [Case("heading", "smc", True), Case("heading", "hosmc", True), Case("heading", "smc", True, 1.0)]
    return run_cases(cases, T=5.0)


def test_metrics_table_has_one_row_per_run_with_the_case_fields(short_runs):
    metrics = metrics_table(short_runs)
    assert len(metrics) == 3
    assert set(metrics.columns) >= {"subsystem", "law", "noise", "percent", "switching", "rms_output",
                                    "rms_actuator", "total_variation", "sign_change_rate"}


def test_case_table_puts_the_thesis_numbers_beside_ours(short_runs):
    metrics = metrics_table(short_runs)
    text = case_table(metrics, "heading")
    smc = metrics[(metrics.law == "smc") & (metrics.percent == 0.0)].iloc[0]
    row = next(line for line in text.splitlines() if line.startswith("| SMC "))
    assert f"{smc.rms_output:.4f}" in row and "55.9469" in row and "2.6042" in row
    assert "2.1759" in next(line for line in text.splitlines() if line.startswith("| HOSMC "))


def test_coefficient_table_lists_every_thesis_value_and_ours_where_run(short_runs):
    text = coefficient_table(metrics_table(short_runs), "heading")
    assert "55.7008" in text and "1.4352" in text                      # thesis SMC 1 %, SDRE-HOSMC 2 %
    one_percent = metrics_table(short_runs).query("percent == 1.0").iloc[0]
    assert f"{one_percent.rms_output:.4f}" in text


def test_gains_and_cost_tables():
    gains = gains_table()
    assert "| heading (v, r, psi) | [-0.6, -0.34, 0] | [1.419, -3.224, 0] | [-1.149, 6.43e+04, 0] |" in gains
    assert "| SDRE | 123 |" in cost_table({"sdre": 123.4})


def test_figures_are_written(short_runs, tmp_path):
    metrics = metrics_table(short_runs)
    paths = [
        plot_responses({"SMC": short_runs[Case("heading", "smc", True)]}, "heading", tmp_path / "r.png", "t"),
        plot_rms_bars(metrics, "heading", tmp_path / "b.png", "t"),
        plot_coefficient_bars(metrics, "heading", tmp_path / "c.png", "t"),
    ]
    for path in paths:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_figures_accept_the_orchestrators_component_prefixed_columns(short_runs, tmp_path):
    frame = short_runs[Case("heading", "smc", True)]
    prefixed = frame.rename(columns={c: f"plant.{c}" for c in ("psi", "r", "v")} | {"delta_r": "controller.delta_r"})
    assert isinstance(prefixed, pd.DataFrame)
    path = plot_responses({"SMC": prefixed}, "heading", tmp_path / "p.png", "prefixed")
    assert path.stat().st_size > 1000


def test_case_table_names_the_switching_each_law_uses_not_the_unused_parameter():
    laws = ("smc", "hosmc", "sdre", "hosmc_3_44b", "sdre_hosmc_3_44b", "smc_5_9", "smc_5_9_fin")
    metrics = pd.DataFrame([{"subsystem": "heading", "law": law, "noise": True, "percent": 0.0, "switching": "tanh",
                             "rms_output": 1.0, "rms_actuator": 1.0, "total_variation": 1.0, "sign_change_rate": 1.0,
                             "overshoot": 1.0, "settling_time": 1.0} for law in laws])
    rows = [[cell.strip() for cell in line.split("|")[1:4]] for line in case_table(metrics, "heading").splitlines()[2:]]
    assert [r[:2] for r in rows] == [["SMC", "tanh"], ["HOSMC", "super-twisting"], ["SDRE", "none"],
                                     ["HOSMC (3.44b)", "sign (3.44b)"], ["SDRE-HOSMC (3.44b)", "sign (3.44b)"],
                                     ["SMC (5.9)", "tanh"], ["eq. 5.9 as fins", "sat (5.9)"]]
    # the thesis's HOSMC numbers still stand beside eq. 3.44b as printed
    assert "2.1759" in case_table(metrics, "heading").splitlines()[5]
