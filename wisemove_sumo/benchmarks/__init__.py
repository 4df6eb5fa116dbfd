"""Benchmarks of `wisemove-sumo bench`, one module per subsystem (see `wisemove_sumo.cli.bench`)."""
