"""Environment errors end as one line and exit status 1 or 2, never as an internal error (70):
output folders that cannot be used (checked before any FMU is loaded), FMUs without a binary this
platform loads, unusable paths, a failed extraction, an unreachable scheduler, a closed pipe."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.reliability.edge_fmus import error_line, one_component, rezipped
from tests.support import ROOT, build_c_gain, run_cli, write_wiring


@pytest.fixture(scope="module")
def gain(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_c_gain(tmp_path_factory.mktemp("env_fmus"), sampled=False)


@pytest.mark.parametrize("folder, message", [
    ("a_file", "output folder {tmp}/a_file is a file; give another folder"),
    ("a_file/sub/out", "output folder {tmp}/a_file/sub/out cannot be created: {tmp}/a_file is a file, not a folder"),
    ("/proc/auv-cosim-out", "output folder /proc/auv-cosim-out cannot be created: No such file or directory"),
])
def test_an_unusable_output_folder_is_refused_before_any_fmu_is_loaded(tmp_path, folder, message):
    (tmp_path / "a_file").write_text("not a folder")
    wiring = one_component(tmp_path / "w.toml", "missing.fmu")  # the FMU is never looked at
    done = run_cli("run", str(wiring), "-o", str(tmp_path / folder))
    assert done.returncode == 2
    assert error_line(done) == "auv-cosim: error: " + message.format(tmp=tmp_path)


def test_a_full_disk_fails_the_run_with_one_line(gain, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.csv").symlink_to("/dev/full")  # every write: ENOSPC
    done = run_cli("run", str(one_component(tmp_path / "w.toml", str(gain))), "-o", str(out), "-q", "--no-plots")
    assert done.returncode == 1
    csv = out / "results.csv"
    assert error_line(done) == f"auv-cosim: failed: cannot write {csv}: No space left on device; no row was written to {csv}"


def test_a_disk_that_fills_up_mid_run_leaves_a_csv_of_whole_rows(gain, tmp_path):
    limit = 3000  # bytes a file may grow to (RLIMIT_FSIZE): the disk is full from there on

    def small_disk() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "run",
                           str(one_component(tmp_path / "w.toml", str(gain))), "-o", str(out), "-q", "--no-plots",
                           "--stop", "1000"], capture_output=True, text=True, cwd=ROOT, timeout=120,
                          preexec_fn=small_disk)
    assert done.returncode == 1
    text = (out / "results.csv").read_text()
    assert limit - 20 < len(text) <= limit and text.endswith("\n")
    rows = [line.split(",") for line in text.splitlines()]
    assert rows[0] == ["time", "c.y"] and all(len(row) == 2 for row in rows)
    last = rows[-1][0]
    assert error_line(done) == (f"auv-cosim: failed: cannot write {out / 'results.csv'}: File too large; results up "
                                f"to t={float(last):g} s in {out / 'results.csv'}")


def test_fmus_without_a_binary_this_platform_loads_are_refused(gain, tmp_path):
    library = "binaries/linux64/CGain.so"
    cases = {
        "NoBinary": (rezipped(gain, tmp_path / "NoBinary.fmu"),
                     f"no binary for this platform ({library}): it has no binaries; ask its supplier for a "
                     "linux64 build"),
        "WindowsOnly": (rezipped(gain, tmp_path / "WindowsOnly.fmu", "binaries/",
                                 rename={library: "binaries/win64/CGain.dll"}),
                        f"no binary for this platform ({library}): it has binaries for win64 only; ask its "
                        "supplier for a linux64 build"),
        "NotElf": (rezipped(gain, tmp_path / "NotElf.fmu", "binaries/", replace={library: b"#!/bin/sh\n"}),
                   f"{library} is not a shared library for linux64 (it starts with b'#!/b')"),
    }
    for name, (fmu, message) in cases.items():
        wiring = one_component(tmp_path / f"{name}.toml", str(fmu))
        done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"))
        assert done.returncode == 2, name
        assert error_line(done) == f"auv-cosim: error: {wiring}: components.c.fmu: {fmu}: {message}"


def test_paths_with_a_nul_byte_or_a_name_too_long_and_bare_xml_files_are_refused(gain, tmp_path):
    long_name = "a" * 300 + ".fmu"
    with zipfile.ZipFile(gain) as archive:
        (tmp_path / "modelDescription.xml").write_bytes(archive.read("modelDescription.xml"))
    cases = {
        "nul": ("a\\u0000b.fmu", "components.c.fmu: the path contains a NUL character"),
        "long": (long_name, f"components.c.fmu: {tmp_path / long_name}: File name too long"),
        "xml": ("modelDescription.xml", f"components.c.fmu: {tmp_path / 'modelDescription.xml'}: not an FMU: an FMU "
                                        "is a zip archive of modelDescription.xml and binaries, not the XML file alone"),
    }
    for name, (fmu, message) in cases.items():
        wiring = one_component(tmp_path / f"{name}.toml", fmu)
        done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"))
        assert done.returncode == 2, name
        assert error_line(done) == f"auv-cosim: error: {wiring}: {message}"
    done = run_cli("info", str(tmp_path / "modelDescription.xml"))
    assert done.returncode == 2 and error_line(done).endswith("not the XML file alone")
    done = run_cli("info", long_name)
    assert done.returncode == 2 and error_line(done) == f"auv-cosim: error: {long_name}: File name too long"


def test_a_failed_extraction_leaves_no_staging_folder_in_the_cache(gain, tmp_path):
    library = "binaries/linux64/CGain.so"
    with zipfile.ZipFile(gain) as archive:
        damaged = archive.read(library)
    damaged = damaged[:4] + bytes(b ^ 0xFF for b in damaged[4:64]) + damaged[64:]  # an ELF whose CRC fails
    fmu = rezipped(gain, tmp_path / "Damaged.fmu", "binaries/")
    with zipfile.ZipFile(fmu) as archive:  # keep the original CRC in the directory, change the bytes
        info, body = archive.getinfo(library), archive.read(library)
    data = fmu.read_bytes()
    start = data.index(body[:64])
    fmu.write_bytes(data[:start] + damaged[:64] + data[start + 64:])
    assert info.compress_type == zipfile.ZIP_STORED
    cache = tmp_path / "cache"
    env = {**os.environ, "AUVCOSIM_CACHE": str(cache)}
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "run",
                           str(one_component(tmp_path / "w.toml", str(fmu))), "-o", str(tmp_path / "out"), "-q"],
                          capture_output=True, text=True, cwd=ROOT, env=env, timeout=120)
    assert done.returncode == 2
    assert error_line(done).startswith(f"auv-cosim: error: {fmu}: cannot unpack it into {cache / 'fmus'}: Bad CRC-32")
    assert list((cache / "fmus").iterdir()) == []


def test_an_unreachable_scheduler_is_one_line_at_once(gain, tmp_path):
    one_component(tmp_path / "w.toml", str(gain))
    campaign = write_wiring(tmp_path / "c.toml", 'wiring = "w.toml"\n[grid]\n"c.k" = [1.0, 2.0]\n')
    done = run_cli("sweep", str(campaign), "-o", str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:1", "-q",
                   timeout=25)  # Dask alone would wait 30 s
    assert done.returncode == 2
    assert error_line(done) == ("auv-cosim: error: cannot reach the Dask scheduler at tcp://127.0.0.1:1: Connection "
                                "refused (start one with `dask scheduler`, or leave out --scheduler to run on local "
                                "workers)")


def test_a_closed_output_pipe_is_one_line(gain):
    reader = subprocess.Popen([sys.executable, "-m", "auv_cosim.orchestrator", "info", str(gain)], cwd=ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    reader.stdout.close()  # as `| head -1` does once it has its line
    assert reader.wait(timeout=60) == 1
    assert reader.stderr.read() == "auv-cosim: error: the output pipe was closed before everything was written\n"
