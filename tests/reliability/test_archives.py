"""Hostile FMU and SSP archives: zip bombs, lying headers and unsafe member names are refused in one
line, and nothing half-unpacked stays in the cache (orchestrator/slaves/archive.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from auv_cosim.orchestrator.errors import UserError
from auv_cosim.orchestrator.slaves import archive
from auv_cosim.orchestrator.slaves.archive import DEFAULT_LIMIT, STAGING, extract_fmu, remove_stale_staging
from tests.support import ROOT, build_c_gain

MIB = 1 << 20


@pytest.fixture()
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    root = tmp_path / "cache"
    monkeypatch.setenv("AUVCOSIM_CACHE", str(root))
    monkeypatch.delenv("AUVCOSIM_MAX_UNPACKED", raising=False)
    return root / "fmus"


@pytest.fixture(scope="module")
def gain(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_c_gain(tmp_path_factory.mktemp("gain"), sampled=False)


def with_member(fmu: Path, out: Path, name: str, size: int = 10, chunk: int = 16 * MIB) -> Path:
    """A copy of an FMU with one more member of `size` zero bytes (deflated: a bomb when large)."""
    out.write_bytes(fmu.read_bytes())
    with zipfile.ZipFile(out, "a", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        info = zipfile.ZipInfo(name)
        info.compress_type = zipfile.ZIP_DEFLATED
        with zf.open(info, "w", force_zip64=size > 1 << 31) as member:
            zeros = bytes(min(chunk, size))
            left = size
            while left:
                member.write(zeros[:left])
                left -= min(left, len(zeros))
    return out


def cache_entries(cache: Path) -> list[str]:
    return sorted(p.name for p in cache.iterdir()) if cache.is_dir() else []


def lie_about_size(path: Path, name: str, declared: int) -> None:
    """Rewrite a member's uncompressed size in its local header and central directory entry."""
    data = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as zf:
        info = zf.getinfo(name)
    local = info.header_offset
    data[local + 22:local + 26] = declared.to_bytes(4, "little")
    central = data.rfind(b"PK\x01\x02")  # our member is the last entry of the central directory
    assert data[central + 46:central + 46 + len(name)] == name.encode()
    data[central + 24:central + 28] = declared.to_bytes(4, "little")
    path.write_bytes(bytes(data))


def test_the_default_bound_refuses_a_bomb_before_writing_a_byte(gain, cache, tmp_path):
    bomb = with_member(gain, tmp_path / "Bomb.fmu", "resources/zeros.bin", 4 * MIB)
    lie_about_size(bomb, "resources/zeros.bin", DEFAULT_LIMIT + MIB)  # a member declaring more than 1 GiB
    assert bomb.stat().st_size < MIB
    started = time.perf_counter()
    with pytest.raises(UserError) as raised:
        extract_fmu(bomb)
    assert time.perf_counter() - started < 5  # refused from the declared sizes, nothing unpacked
    message = str(raised.value)
    assert "\n" not in message and "'resources/zeros.bin', 1 GiB" in message
    assert "likely zip bomb" in message and "AUVCOSIM_MAX_UNPACKED" in message
    assert cache_entries(cache) == []  # no staging folder, no half-unpacked FMU


def test_the_bound_is_configurable_and_a_bad_value_names_the_variable(gain, cache, tmp_path, monkeypatch):
    fmu = with_member(gain, tmp_path / "Tables.fmu", "resources/table.bin", 8 * MIB)
    monkeypatch.setenv("AUVCOSIM_MAX_UNPACKED", "4M")
    with pytest.raises(UserError, match=r"declare 8(\.\d+)? MiB unpacked .*the bound is 4 MiB"):
        extract_fmu(fmu)
    monkeypatch.setenv("AUVCOSIM_MAX_UNPACKED", "16MiB")
    unpacked = extract_fmu(fmu)
    assert (unpacked / "resources" / "table.bin").stat().st_size == 8 * MIB
    monkeypatch.setenv("AUVCOSIM_MAX_UNPACKED", "lots")
    with pytest.raises(UserError, match=r"^AUVCOSIM_MAX_UNPACKED='lots': not a size; give bytes or a size"):
        extract_fmu(with_member(gain, tmp_path / "Other.fmu", "resources/x.bin"))


def test_a_member_that_unpacks_to_more_than_it_declares_is_refused(gain, cache, tmp_path):
    fmu = with_member(gain, tmp_path / "Liar.fmu", "resources/liar.bin", 32 * MIB)
    lie_about_size(fmu, "resources/liar.bin", 1024)
    with zipfile.ZipFile(fmu) as zf:
        assert zf.getinfo("resources/liar.bin").file_size == 1024
    with pytest.raises(UserError, match=r"Liar\.fmu: cannot unpack it into .*liar\.bin"):
        extract_fmu(fmu)
    assert cache_entries(cache) == []


@pytest.mark.parametrize("name, reason", [
    ("/tmp/evil.txt", "an absolute path"),
    ("../../evil.txt", "a '..' part"),
    ("resources/../../evil.txt", "a '..' part"),
    ("C:/Windows/evil.txt", "a colon"),
    ("resources/a:b", "a colon"),
    ("resources\\evil.txt", "a backslash"),
])
def test_an_unsafe_member_name_is_refused_and_nothing_is_written(gain, cache, tmp_path, name, reason):
    fmu = with_member(gain, tmp_path / "Evil.fmu", name)
    with pytest.raises(UserError) as raised:
        extract_fmu(fmu)
    assert str(raised.value) == f"{fmu}: member {name!r} has {archive.unsafe_name(name)}; refused"
    assert reason in str(raised.value)
    assert cache_entries(cache) == [] and not (tmp_path / "evil.txt").exists()


def test_an_unsafe_member_ends_a_run_with_exit_2_and_one_line(gain, tmp_path):
    fmu = with_member(gain, tmp_path / "CGain.fmu", "resources\\evil.txt")
    (tmp_path / "ref.csv").write_text('"time","y"\n0.0,0.0\n1.0,0.0\n')
    env = {**os.environ, "AUVCOSIM_CACHE": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "validate", str(fmu), "--reference",
                           str(tmp_path / "ref.csv")], capture_output=True, text=True, cwd=ROOT, env=env,
                          timeout=120)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [
        f"auv-cosim: error: {fmu}: member 'resources\\\\evil.txt' has a backslash (an archive's paths use "
        "forward slashes); refused"]
    assert cache_entries(tmp_path / "cache" / "fmus") == []


def test_ctrl_c_while_unpacking_leaves_no_staging_folder(gain, tmp_path):
    fmu = with_member(gain, tmp_path / "Big.fmu", "resources/big.bin", 384 * MIB, chunk=MIB)
    cache = tmp_path / "cache"
    code = ("import sys; from pathlib import Path; from auv_cosim.orchestrator.slaves.archive import extract_fmu\n"
            "print('go', flush=True); extract_fmu(Path(sys.argv[1]))")
    child = subprocess.Popen([sys.executable, "-c", code, str(fmu)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, cwd=ROOT, env={**os.environ, "AUVCOSIM_CACHE": str(cache)})
    assert child.stdout.readline() == "go\n"
    deadline = time.monotonic() + 30
    while not list((cache / "fmus").glob(f"{STAGING}*/resources/big.bin")) and time.monotonic() < deadline:
        time.sleep(0.01)
    child.send_signal(signal.SIGINT)
    _, stderr = child.communicate(timeout=60)
    assert child.returncode != 0 and "KeyboardInterrupt" in stderr  # it was stopped while unpacking
    assert cache_entries(cache / "fmus") == []


def test_a_killed_extraction_leaves_a_staging_folder_that_the_next_one_removes(gain, cache, tmp_path):
    cache.mkdir(parents=True)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)  # a process that has ended
    import socket

    abandoned = cache / f"{STAGING}{socket.gethostname()}-{pid}-abc123"
    (abandoned / "resources").mkdir(parents=True)
    (abandoned / "resources" / "half.bin").write_bytes(bytes(1000))
    running = cache / f"{STAGING}{socket.gethostname()}-{os.getpid()}-def456"  # this process: still in use
    running.mkdir()
    assert remove_stale_staging(cache) == [abandoned]
    unpacked = extract_fmu(gain)
    assert cache_entries(cache) == sorted([running.name, unpacked.name])


def ssp_with(tmp_path: Path, name: str, size: int = 10) -> Path:
    path = tmp_path / "system.ssp"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("SystemStructure.ssd", "<x/>")
        zf.writestr(name, bytes(size))
    return path


def test_an_ssp_archive_has_the_same_bounds_and_name_rules(tmp_path, monkeypatch):
    from auv_cosim.orchestrator.ssp.reader import load_ssp

    work = tmp_path / "work"
    work.mkdir()
    with pytest.raises(UserError, match=r"member '\.\./escape\.txt' has a '\.\.' part"):
        load_ssp(ssp_with(tmp_path, "../escape.txt"), work)
    monkeypatch.setenv("AUVCOSIM_MAX_UNPACKED", "1M")
    with pytest.raises(UserError, match=r"'resources/zeros\.bin', 2 MiB\); refused as a likely zip bomb"):
        load_ssp(ssp_with(tmp_path, "resources/zeros.bin", 2 * MIB), work)
    assert list(work.iterdir()) == [] and not (tmp_path / "escape.txt").exists()


def test_xml_bombs_and_external_entities_in_a_model_description_are_refused(tmp_path, cache, monkeypatch):
    from auv_cosim.orchestrator.slaves.description import read_fmu

    body = ('<fmiModelDescription fmiVersion="2.0" modelName="&x;" guid="g"><CoSimulation modelIdentifier="m"/>'
            "<ModelVariables/><ModelStructure/></fmiModelDescription>")
    laughs = "".join(f'<!ENTITY l{i + 1} "{f"&l{i};" * 10}">' for i in range(9))
    documents = {
        "laughs": f'<?xml version="1.0"?><!DOCTYPE d [<!ENTITY l0 "lol">{laughs}<!ENTITY x "&l9;">]>{body}',
        "external": f'<?xml version="1.0"?><!DOCTYPE d [<!ENTITY x SYSTEM "file:///etc/hostname">]>{body}',
    }
    for name, text in documents.items():
        fmu = tmp_path / f"{name}.fmu"
        with zipfile.ZipFile(fmu, "w") as zf:
            zf.writestr("modelDescription.xml", text)
        with pytest.raises(UserError, match=rf"^{fmu}: unreadable modelDescription.xml: "):
            read_fmu(fmu)
    big = tmp_path / "big.fmu"
    with zipfile.ZipFile(big, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("modelDescription.xml", '<?xml version="1.0"?>' + " " * (2 * MIB) + body)
    monkeypatch.setenv("AUVCOSIM_MAX_UNPACKED", "1M")
    with pytest.raises(UserError, match=r"its modelDescription.xml declares 2 MiB, more than the bound of 1 MiB"):
        read_fmu(big)
