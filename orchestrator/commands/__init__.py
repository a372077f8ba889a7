"""The `auv-cosim` command line: `cli` parses and dispatches, one module per command."""
