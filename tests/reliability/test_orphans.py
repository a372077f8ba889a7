"""Isolated workers die with their master, also when it is killed outright while they start up."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.support import ROOT, build_c_gain

MASTER = """
import os, signal, sys
from pathlib import Path
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu
from auv_cosim.orchestrator.slaves.isolation import IsolatedInstance
info = read_fmu(Path(sys.argv[1]))
unzipped = extract_fmu(info.path)
worker = IsolatedInstance("gain", info, unzipped, lambda *entry: None, [], [])
print(worker._process.pid, flush=True)
os.kill(os.getpid(), signal.SIGKILL)  # the master dies while its worker is still starting up
"""


def running(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")  # a zombie has ended; only its parent's reaping is left


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_a_worker_whose_master_is_killed_during_start_up_ends_without_a_traceback(tmp_path):
    gain = build_c_gain(tmp_path, sampled=False)
    master = subprocess.Popen([sys.executable, "-c", MASTER, str(gain)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, cwd=ROOT,
                              env={**os.environ, "AUVCOSIM_CACHE": str(tmp_path / "cache")})
    worker = int(master.stdout.readline())
    master.wait(timeout=60)
    deadline = time.monotonic() + 20
    while running(worker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not running(worker)
    stderr = master.stderr.read()  # the worker wrote here too: its end closed the pipe
    assert "Traceback" not in stderr and "BrokenPipeError" not in stderr, stderr
