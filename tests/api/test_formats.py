"""Results in MAT (Dymola's trajectory layout) and Parquet (units and provenance in its schema):
the same numbers as the CSV, read back by the Python API and by validate."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from scipy.io import loadmat

import auv_cosim
from auv_cosim.orchestrator.results.formats import convert, read_results
from tests.support import ROOT, run_cli


@pytest.fixture
def runs(docking, tmp_path):
    return {fmt: auv_cosim.simulate(docking, stop=3.0, output=tmp_path / fmt, format=fmt)
            for fmt in ("csv", "mat", "parquet")}


def test_every_format_reads_back_to_the_csvs_numbers_bit_for_bit(runs):
    csv = runs["csv"].df
    for fmt in ("mat", "parquet"):
        result = runs[fmt]
        assert result.results.name == f"results.{fmt}"
        assert not (result.out_dir / "results.csv").exists()  # the journal is gone once the file is written
        numeric = csv.select_dtypes("number")
        pd.testing.assert_frame_equal(result.df[numeric.columns].astype(float), numeric.astype(float))
        assert result.units == runs["csv"].units
        assert result.meta["columns"]["plant.u"]["unit"] == "m/s"  # the sidecar stays beside every format


def test_the_mat_file_has_dymolas_trajectory_layout(runs):
    mat = loadmat(runs["mat"].results, chars_as_strings=False)
    assert ["".join(row).strip() for row in mat["Aclass"]] == ["Atrajectory", "1.1", "", "binTrans"]
    names = ["".join(column).rstrip() for column in mat["name"].T]  # binTrans: a name per column
    descriptions = ["".join(column).rstrip() for column in mat["description"].T]
    assert names[0] == "time" and "plant.u" in names
    assert descriptions[names.index("plant.u")].endswith("[m/s]")
    info = mat["dataInfo"]
    assert info.shape == (4, len(names)) and list(info[:, 0]) == [0, 1, 0, -1]
    u = names.index("plant.u")
    assert list(info[:, u]) == [2, u + 1, 0, -1]
    data = mat["data_2"]  # one row per variable, time first
    assert data.shape == (len(names), 61)
    np.testing.assert_array_equal(data[0], runs["csv"].df.index.to_numpy())
    np.testing.assert_array_equal(data[u], runs["csv"].df["plant.u"].to_numpy())
    np.testing.assert_array_equal(mat["data_1"], [[0.0, 3.0]])


def test_the_parquet_schema_holds_units_and_provenance(runs):
    schema = pq.read_schema(runs["parquet"].results)
    assert schema.field("plant.u").metadata[b"unit"] == b"m/s"
    meta = json.loads(schema.metadata[b"auv_cosim"])
    assert set(meta) >= {"columns", "fmus", "wiring", "versions"}
    assert meta["fmus"]["plant"]["sha256"] == runs["csv"].meta["fmus"]["plant"]["sha256"]


def test_run_format_and_the_wiring_key(docking, tmp_path):
    done = run_cli("run", str(docking), "--stop", "1", "--no-plots", "--format", "parquet", "-o", str(tmp_path / "p"))
    assert done.returncode == 0, done.stderr
    assert f"results: {tmp_path / 'p' / 'results.parquet'}" in done.stdout
    keyed = tmp_path / "keyed.toml"
    keyed.write_text(docking.read_text().replace("[output]", '[output]\nformat = "mat"'))
    assert auv_cosim.simulate(keyed, stop=1.0, output=tmp_path / "m").results.suffix == ".mat"
    bad = run_cli("run", str(docking), "--format", "hdf5")
    assert bad.returncode == 2 and "invalid choice: 'hdf5'" in bad.stderr


@pytest.mark.parametrize("fmt", ["mat", "parquet"])
def test_validate_reads_references_and_inputs_in_every_format(built_fmus, tmp_path, fmt):
    case = ROOT / "examples" / "validation" / "AuvController" / "heading_step"
    for name in ("AuvController_in.csv", "AuvController_ref.csv"):
        shutil.copy(case / name, tmp_path / name)
        convert(tmp_path / name, fmt)
    done = run_cli("validate", str(built_fmus / "AuvController.fmu"), "--input", str(tmp_path / f"AuvController_in.{fmt}"),
                   "--reference", str(tmp_path / f"AuvController_ref.{fmt}"), "--opt", str(case / "AuvController_ref.opt"),
                   "-o", str(tmp_path / "plots"), "--json")
    as_csv = run_cli("validate", str(built_fmus / "AuvController.fmu"), "--input", str(case / "AuvController_in.csv"),
                     "--reference", str(case / "AuvController_ref.csv"), "-o", str(tmp_path / "plots_csv"), "--json")
    report, reference = json.loads(done.stdout), json.loads(as_csv.stdout)
    assert report["passed"] and reference["passed"]
    assert report["signals"] == reference["signals"]


def test_an_unknown_suffix_is_a_one_line_error(tmp_path):
    path = tmp_path / "results.h5"
    path.write_bytes(b"\x89HDF")
    with pytest.raises(auv_cosim.UserError, match=r"results\.h5: unknown results format '\.h5'; give a \.csv, \.mat"):
        read_results(path)
