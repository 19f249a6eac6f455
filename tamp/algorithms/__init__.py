"""TAMP algorithms: incremental, focused and adaptive, over a shared stream runtime."""
