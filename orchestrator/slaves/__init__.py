"""Slaves: importing a component and driving one instance of it (FMI 2.0, FMI 3.0, isolated, Python, source)."""
