"""``tamp batch``: many (problem, seed) solves for data generation, each in its own worker
process (locally, or as Ray tasks), one JSON record per run in a JSON-lines file.

    from tamp.batch import run_batch, read_records
    run_batch("domains/blocks2d", "runs.jsonl", seeds=range(1, 101), workers=2)
    solved = [r for r in read_records("runs.jsonl") if r["status"] == "solved"]

The file loads as a table with ``pandas.read_json("runs.jsonl", lines=True)`` or as a dataset
with ``datasets.load_dataset("json", data_files="runs.jsonl")``.
"""
from tamp.batch.jobs import CRASHED, KILLED, Files, Job, run_isolated, solve_job
from tamp.batch.records import read_records, summary
from tamp.batch.runner import BatchReport, parse_seeds, run_batch

__all__ = ["BatchReport", "CRASHED", "Files", "Job", "KILLED", "parse_seeds", "read_records", "run_batch",
           "run_isolated", "solve_job", "summary"]
