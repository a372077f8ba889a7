"""The execution core: the system structure, the master algorithm, manipulators and one run's life cycle."""
