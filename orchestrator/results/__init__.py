"""Results: observers of a run, the CSV and its metadata sidecar, tables and plots."""
