"""Campaigns: parameter sweeps and Monte Carlo studies of one wiring file (docs/campaigns.md).

One module per concern: `spec` (the campaign file -> its cases), `metrics`
(what a run is reduced to), `case` (one case's run and record, what a worker
executes), `runner` (resumption, the local pool or a Dask cluster, dying
workers), `summary` (summary.csv and summary.png) and `cli` (`auv-cosim sweep`).
"""

from importlib import import_module
from typing import Any

__all__ = ["Campaign", "CampaignResult", "Case", "load_campaign", "run_campaign"]

# Loaded on first use (PEP 562): every `auv-cosim` command imports this package to register
# `sweep`, and a run of one wiring file needs neither the runner nor the spec (25 ms).
_HOMES = {"CampaignResult": "runner", "run_campaign": "runner", "Campaign": "spec", "Case": "spec",
          "load_campaign": "spec"}


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_HOMES[name]}", __name__), name)
