"""Validating one FMU against reference results, and FMI Cross-Check trees of them."""
