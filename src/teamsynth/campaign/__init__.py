"""Campaigns: many runs of scenario variants, each in its own limited process, on this
machine's cores or a Ray cluster, with the results in one DuckDB file.

spec (the campaign file) -> tasks (one per run, plain data) -> execute (a worker process per
run, on an engine) -> store (the runs table) -> report (summary and picture). It sits above
runtime (a worker simulates) and below view and cli, which render what it returns.
"""
