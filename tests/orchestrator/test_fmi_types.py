"""Third-party-like FMUs in C (tests/fmus/c/types.c): all five FMI 2.0 types in connections,
logging, parameters, --set and events; outputs without declared dependencies; discard with a
request to terminate. Every value asserted follows from types.c's equations."""

from __future__ import annotations

import csv
import io
import zipfile
from pathlib import Path

import pytest

from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.results.observers import csv_field
from tests.support import build_c_types, run_cli, write_wiring

FIVE = ("r", "i", "b", "s", "e")
QUOTED = 'say "hi", then'


@pytest.fixture(scope="module")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("c_types")
    return {"CTypes": build_c_types(out, sampled=False), "CSampledTypes": build_c_types(out, sampled=True),
            "CTypesLite": build_c_types(out, sampled=False, identifier="CTypesLite",
                                        items=(("Off", 1), ("Slow", 5)))}


def rows(csv_path: Path) -> list[dict[str, str]]:
    with csv_path.open(newline="") as f:
        return list(csv.DictReader(f))


def simulate(tmp_path: Path, text: str, warnings: list[str] | None = None):
    wiring = load_wiring(write_wiring(tmp_path / "system.toml", text))
    result = run(wiring, tmp_path / "out", say=(warnings.append if warnings is not None else lambda _: None))
    return result, rows(result.csv)


def one(fmu: Path, parameters: str, events: str = "", experiment: str = "") -> str:
    return f"""
        [experiment]
        stop = 0.4
        step = 0.1
        {experiment}
        [components.a]
        fmu = "{fmu}"
        parameters = {{ {parameters} }}
        {events}
        """


EVENTS = """
        [[events]]
        time = 0.2
        set = { "a.r_in" = 1.5, "a.i_in" = 4, "a.b_in" = true, "a.s_in" = "x,y", "a.e_in" = "Fast" }
        """


def test_every_type_is_logged_set_and_changed_by_events_in_the_same_row(fmus, tmp_path):
    result, data = simulate(tmp_path, one(fmus["CTypes"], f"label = '{QUOTED}', mode = \"Slow\", k = 3.0", EVENTS))
    assert result.status == "completed", result.message
    header = result.csv.read_text().splitlines()[0]
    assert header == "time,a.r_out,a.i_out,a.b_out,a.s_out,a.e_out,a.clock"
    before = {"a.r_out": "0.0", "a.i_out": "1", "a.b_out": "1", "a.s_out": QUOTED, "a.e_out": "5"}
    after = {"a.r_out": "4.5", "a.i_out": "5", "a.b_out": "0", "a.s_out": QUOTED + "x,y", "a.e_out": "10"}
    for row in data:  # the events act at t = 0.2 on unconnected feedthrough inputs: in that row
        assert {k: row[k] for k in before} == (after if float(row["time"]) >= 0.2 - 1e-9 else before), row
    # Booleans as 0/1, Enumerations as their value, strings quoted as the csv module quotes them
    assert result.csv.read_text().splitlines()[3] == '0.2,4.5,5,0,"say ""hi"", thenx,y",10,0.2'


def test_an_event_reaches_a_feedthrough_output_at_once_also_beside_connected_inputs(fmus, tmp_path):
    text = f"""
        connections = ["src.r_out -> a.r_in"]
        [experiment]
        stop = 0.3
        step = 0.1
        [components.src]
        fmu = "{fmus['CSampledTypes']}"
        [components.a]
        fmu = "{fmus['CTypes']}"
        [[events]]
        time = 0.1
        set = {{ "a.i_in" = 7, "a.s_in" = "now" }}
        """
    _, data = simulate(tmp_path, text)
    assert [(row["a.i_out"], row["a.s_out"]) for row in data] == [("1", ">"), ("8", ">now"), ("8", ">now"),
                                                                   ("8", ">now")]


def test_the_delayed_exchange_shows_an_event_after_the_next_step_as_its_peers_do(fmus, tmp_path):
    text = one(fmus["CTypes"], "", EVENTS, 'exchange = "delayed"')
    _, data = simulate(tmp_path, text)
    assert [row["a.i_out"] for row in data] == ["1", "1", "1", "5", "5"]


@pytest.mark.parametrize("mode, expected", [('"Fast"', "10"), ("5", "5"), ('"5"', "5"), ("1", "1")])
def test_an_enumeration_parameter_is_given_by_item_name_or_value(fmus, tmp_path, mode, expected):
    _, data = simulate(tmp_path, one(fmus["CTypes"], f"mode = {mode}"))
    assert {row["a.e_out"] for row in data} == {expected}


def test_set_on_the_command_line_takes_enumerations_by_name_or_value_and_any_string(fmus, tmp_path):
    wiring = write_wiring(tmp_path / "w.toml", one(fmus["CTypes"], ""))
    for value, expected in (("Fast", "10"), ("5", "5")):
        done = run_cli("run", str(wiring), "-o", str(tmp_path / value), "-q", "--no-plots",
                       "--set", f"a.mode={value}", "--set", f"a.label={QUOTED}")
        assert done.returncode == 0, done.stderr
        data = rows(tmp_path / value / "results.csv")
        assert {(row["a.e_out"], row["a.s_out"]) for row in data} == {(expected, QUOTED)}
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "bad"), "-q", "--set", "a.mode=Medium")
    assert done.returncode == 2
    message, = done.stderr.strip().splitlines()
    assert "a.mode" in message and message.endswith(": 'Medium' is not an item of mode's enumeration Mode (give an item by name or "
                            "value: Off = 1, Slow = 5, Fast = 10)")


def test_an_enumeration_value_that_is_no_item_is_refused(fmus, tmp_path):
    with pytest.raises(WiringError, match=r"mode: 2 is not an item of mode's enumeration Mode \(give an item by "
                                          r"name or value: Off = 1, Slow = 5, Fast = 10\)"):
        prepare(load_wiring(write_wiring(tmp_path / "w.toml", one(fmus["CTypes"], "mode = 2"))))


def two(source: Path, target: Path, connections: list[str], experiment: str = "") -> str:
    return f"""
        connections = {connections!r}
        [experiment]
        stop = 0.3
        step = 0.1
        {experiment}
        [components.a]
        fmu = "{source}"
        parameters = {{ label = "a" }}
        [components.b]
        fmu = "{target}"
        parameters = {{ label = "b", mode = "Slow" }}
        """.replace("'", '"')


def wiring_error(tmp_path: Path, text: str) -> str:
    with pytest.raises(WiringError) as caught:
        prepare(load_wiring(write_wiring(tmp_path / "w.toml", text)))
    assert "\n" not in str(caught.value)
    return str(caught.value)


def test_enumerations_connect_when_the_target_has_every_item_of_the_source(fmus, tmp_path):
    lite, full = fmus["CTypesLite"], fmus["CTypes"]
    system = prepare(load_wiring(write_wiring(tmp_path / "w.toml", two(lite, full, ["a.e_out -> b.e_in"]))))
    assert [(l.output.declared_type, l.input.items) for l in system.links] == [
        ("Mode", (("Off", 1), ("Slow", 5), ("Fast", 10)))]
    message = wiring_error(tmp_path, two(full, lite, ["a.e_out -> b.e_in"]))
    assert message.endswith("connections[0]: enumeration mismatch: a.e_out (Mode) has item Fast = 10, b.e_in (Mode) "
                            "has not (connect enumerations whose target has every item of the source; b.e_in has "
                            "Off = 1, Slow = 5)")
    message = wiring_error(tmp_path, two(full, full, ["a.s_out -> b.e_in"]))
    assert message.endswith("connections[0]: type mismatch: a.s_out is String, b.e_in is Enumeration (connect "
                            "variables of one type (Real, Integer, Boolean, String or Enumeration))")


LOOP = [f"a.{x}_out -> b.{x}_in" for x in FIVE] + [f"b.{x}_out -> a.{x}_in" for x in FIVE]


@pytest.mark.parametrize("experiment, i_a, s_a, s_b", [
    # delayed: each step reads the other's outputs of the step before; the outputs at t0 are those
    # computed at fmi2ExitInitializationMode from the inputs of initialization (i_in = 1): i_out(t_k) = k + 2
    ('exchange = "delayed"', ["2", "3", "4", "5"], ["a>", "ab>", "aba>", "abab>"], ["b>", "ba>", "bab>", "baba>"]),
    # Gauss-Seidel, a then b: b steps from a's new outputs, so b's string grows twice as fast
    ('algorithm = "gauss-seidel"', ["2", "3", "5", "7"], ["a>", "ab>", "abab>", "ababab>"],
     ["b>", "bab>", "babab>", "bababab>"]),
])
def test_a_loop_without_declared_dependencies_runs_with_a_warning_where_it_cannot_deadlock(
        fmus, tmp_path, experiment, i_a, s_a, s_b):
    warnings: list[str] = []
    result, data = simulate(tmp_path, two(fmus["CSampledTypes"], fmus["CSampledTypes"], LOOP, experiment), warnings)
    assert result.status == "completed", result.message
    assert [row["a.i_out"] for row in data] == i_a
    assert [(row["a.s_out"], row["b.s_out"]) for row in data] == list(zip(s_a, s_b))
    assert {row["b.e_out"] for row in data[1:]} == {"5"}  # max(e_in, mode = Slow)
    loop = [w for w in warnings if "loop through outputs without declared dependencies" in w]
    assert len(loop) == 1 and "a, b declare no ModelStructure dependencies" in loop[0]


def test_the_consistent_exchange_refuses_such_a_loop_and_names_the_settings_that_run_it(fmus, tmp_path):
    message = wiring_error(tmp_path, two(fmus["CSampledTypes"], fmus["CSampledTypes"], LOOP))
    assert "connections: loop through outputs without declared dependencies: a." in message
    assert message.endswith('(the consistent exchange cannot order it; run it with experiment.exchange = "delayed" '
                            'or experiment.algorithm = "gauss-seidel")')


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_discard_with_terminate_logs_the_last_point_at_the_last_successful_time(fmus, tmp_path, algorithm):
    text = one(fmus["CTypes"], "stop_at = 0.35", experiment=f'algorithm = "{algorithm}"').replace("0.4", "1.0")
    result, data = simulate(tmp_path, text)
    assert result.status == "stopped"
    assert result.message == "a requested termination at t=0.35 s"
    assert [row["time"] for row in data][-2:] == ["0.3", "0.35"]
    assert data[-1]["a.clock"] == "0.35"  # outputs read at that time
    assert result.end_time == 0.35


def test_the_last_point_of_a_terminated_run_is_logged_also_between_decimated_rows(fmus, tmp_path):
    text = one(fmus["CTypes"], "stop_at = 0.35").replace("0.4", "1.0") + "[output]\ninterval = 0.2\n"
    _, data = simulate(tmp_path, text)
    assert [(row["time"], row["a.clock"]) for row in data] == [("0.0", "0.0"), ("0.2", "0.2"), ("0.35", "0.35")]


@pytest.mark.parametrize("text", ["plain", "", 'say "hi", then', "a,b", "line\nbreak", "cr\rx", '"', " pad "])
def test_strings_are_written_as_the_csv_module_writes_them(text):
    expected = io.StringIO()  # the default dialect, whose line end "\r\n" makes it quote a lone "\r" too
    csv.writer(expected).writerow([0.5, text, 1])
    assert "0.5," + csv_field(text) + ",1\r\n" == expected.getvalue()
    assert next(csv.reader(io.StringIO("0.5," + csv_field(text) + ",1\n"))) == ["0.5", text, "1"]


def test_export_ssp_carries_every_type_schema_valid_and_runs_back_to_the_same_rows(fmus, tmp_path):
    from lxml import etree

    from auv_cosim.orchestrator.ssp import export_ssp
    from tests.interop.test_ssp_export import NS, validate

    text = two(fmus["CSampledTypes"], fmus["CSampledTypes"], LOOP, 'exchange = "delayed"') + f"""
        [components.c]
        fmu = "{fmus['CTypes']}"
        [[events]]
        time = 0.1
        set = {{ "c.e_in" = "Fast", "c.s_in" = '{QUOTED}', "c.b_in" = true, "c.i_in" = -3 }}
        """
    wiring = load_wiring(write_wiring(tmp_path / "loop.toml", text))
    ssp = export_ssp(wiring, tmp_path / "loop.ssp")
    with zipfile.ZipFile(ssp) as archive:
        ssd = validate(archive.read("SystemStructure.ssd"), "SystemStructureDescription.xsd")
        ssv = validate(archive.read("resources/b.ssv"), "SystemStructureParameterValues.xsd")
    assert [(i.get("name"), i.get("value")) for i in ssd.iterfind("ssd:Enumerations/ssc:Enumeration[@name='Mode']/"
                                                                  "ssc:Item", NS)] == [("Off", "1"), ("Slow", "5"),
                                                                                       ("Fast", "10")]
    e_in = ssd.find("ssd:System/ssd:Elements/ssd:Component[@name='a']/ssd:Connectors/ssd:Connector[@name='e_in']", NS)
    assert etree.QName(e_in[0]).localname == "Enumeration" and e_in[0].get("name") == "Mode"
    assert ssv.find("ssv:Parameters/ssv:Parameter[@name='mode']/ssv:Enumeration", NS).get("value") == "Slow"
    direct = run(wiring, tmp_path / "direct", say=lambda _: None)
    again = run_cli("run", str(ssp), "-o", str(tmp_path / "again"), "-q", "--no-plots")
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "again" / "results.csv").read_text() == direct.csv.read_text()
    assert [row["c.e_out"] + row["c.s_out"] for row in rows(direct.csv)][1:3] == ["1>", "10>" + QUOTED]


def test_a_column_name_with_a_comma_is_quoted_in_the_header(tmp_path):
    from auv_cosim.orchestrator.results.observers import CsvObserver

    observer = CsvObserver(tmp_path / "r.csv")
    observer.start(["a.x[1,2]", "a.s"])
    observer.observe(0.0, [1.5, "p,q"])
    observer.finish()
    assert list(csv.reader((tmp_path / "r.csv").open(newline=""))) == [["time", "a.x[1,2]", "a.s"],
                                                                      ["0.0", "1.5", "p,q"]]
