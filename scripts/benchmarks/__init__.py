"""Benchmark modules for scripts/bench.py, one per subsystem."""
