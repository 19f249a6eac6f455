"""Benchmark helpers: the shared task list, external planners and validators for comparison."""
