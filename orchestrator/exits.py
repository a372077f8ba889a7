"""The exit statuses of every command (sysexits' EX_SOFTWARE for our own bugs)."""

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_BUG, EXIT_INTERRUPTED = 0, 1, 2, 70, 130
