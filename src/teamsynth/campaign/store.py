"""A campaign's results: one DuckDB file, a `runs` table of one row per finished run.

Each record is inserted as its run ends, in its own transaction, so an interrupted campaign
keeps every run it finished and a rerun skips them (`finished`). The columns are the run's
parameters (gen_*: the generator's, set_*: the run settings'), the scenario's shape, the
outcome and its reason, counts read off the trace, and the measured times; `TIMING` names
the columns that differ from one run of the same task to the next.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from teamsynth.errors import TeamsynthError

#: (column, DuckDB type), in table order
COLUMNS = (
    ("run_id", "VARCHAR PRIMARY KEY"),
    ("campaign", "VARCHAR"),
    ("scenario", "VARCHAR"),
    ("file", "VARCHAR"),
    ("rows", "INTEGER"),
    ("cols", "INTEGER"),
    ("agents", "INTEGER"),
    ("fliers", "INTEGER"),
    ("walkers", "INTEGER"),
    ("hidden", "INTEGER"),
    ("gen_rows", "INTEGER"),
    ("gen_cols", "INTEGER"),
    ("gen_rooms", "INTEGER[]"),
    ("gen_open", "BOOLEAN"),
    ("gen_gaps", "INTEGER"),
    ("gen_doors", "INTEGER"),
    ("gen_uncertain", "INTEGER"),
    ("gen_blocked", "INTEGER"),
    ("gen_interior_walls", "INTEGER"),
    ("gen_fliers", "INTEGER"),
    ("gen_walkers", "INTEGER"),
    ("gen_objective", "VARCHAR"),
    ("gen_others", "VARCHAR"),
    ("gen_seed", "INTEGER"),
    ("set_coordination", "VARCHAR"),
    ("set_assign", "VARCHAR"),
    ("set_sensing_range", "INTEGER"),
    ("set_others", "VARCHAR"),
    ("set_cycles", "INTEGER"),
    ("set_deadlock_ticks", "INTEGER"),
    ("set_max_ticks", "INTEGER"),
    ("repetition", "INTEGER"),
    ("outcome", "VARCHAR"),
    ("success", "BOOLEAN"),
    ("reason", "VARCHAR"),
    ("ticks", "INTEGER"),
    ("syntheses", "INTEGER"),
    ("helpers", "VARCHAR[]"),
    ("help_requests", "INTEGER"),
    ("discovered", "INTEGER"),
    ("resolved", "INTEGER"),
    ("synthesis_times", "DOUBLE[]"),
    ("first_synthesis_times", "DOUBLE[]"),
    ("resynthesis_times", "DOUBLE[]"),
    ("synthesis_s", "DOUBLE"),
    ("setup_s", "DOUBLE"),
    ("run_s", "DOUBLE"),
    ("wall_s", "DOUBLE"),
    ("cpu_s", "DOUBLE"),
    ("maxrss_mib", "DOUBLE"),
)
NAMES = tuple(name for name, _ in COLUMNS)
#: measured, so different on every run of the same task: left out when runs are compared
TIMING = (
    "synthesis_times", "first_synthesis_times", "resynthesis_times", "synthesis_s", "setup_s",
    "run_s", "wall_s", "cpu_s", "maxrss_mib",
)  # fmt: skip


def _duckdb() -> Any:
    import duckdb

    return duckdb


class Store:
    """The campaign's database file, open for the campaign's run (or read by a report)."""

    def __init__(self, path: str | Path, read_only: bool = False):
        duckdb = _duckdb()
        self.path = Path(path)
        if read_only and not self.path.is_file():
            raise TeamsynthError(f"{path}: no such campaign database")
        try:
            if not read_only:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            self.db = duckdb.connect(str(self.path), read_only=read_only)
        except (duckdb.Error, OSError) as e:
            raise TeamsynthError(f"{path}: cannot open the campaign database: {e}") from e
        if not read_only:
            columns = ", ".join(f"{name} {kind}" for name, kind in COLUMNS)
            self.db.execute(f"CREATE TABLE IF NOT EXISTS runs ({columns})")
        self._check_schema()

    def _check_schema(self) -> None:
        try:
            have = [row[0] for row in self.db.execute("DESCRIBE runs").fetchall()]
        except _duckdb().Error as e:
            raise TeamsynthError(f"{self.path}: not a campaign database (no runs table)") from e
        if tuple(have) != NAMES:
            raise TeamsynthError(
                f"{self.path}: its runs table has other columns than this teamsynth writes"
            )

    def finished(self, failed_too: bool = True) -> set[str]:
        """The run ids recorded (`failed_too` False: not those that failed, to run again)."""
        from teamsynth.campaign.execute import FAILED

        query = "SELECT run_id FROM runs"
        if not failed_too:
            query += f" WHERE outcome NOT IN ({', '.join('?' for _ in FAILED)})"
            return {r[0] for r in self.db.execute(query, list(FAILED)).fetchall()}
        return {r[0] for r in self.db.execute(query).fetchall()}

    def insert(self, record: dict[str, Any]) -> None:
        """One run's record (replacing an earlier failed one of the same run)."""
        values = [record.get(name) for name in NAMES]
        marks = ", ".join("?" for _ in NAMES)
        self.db.execute(f"INSERT OR REPLACE INTO runs VALUES ({marks})", values)

    def rows(self, columns: Iterable[str] = NAMES) -> list[dict[str, Any]]:
        """Every run, ordered by run id."""
        names = list(columns)
        query = f"SELECT {', '.join(names)} FROM runs ORDER BY run_id"
        return [dict(zip(names, row, strict=True)) for row in self.db.execute(query).fetchall()]

    def query(self, sql: str, params: list[Any] | None = None) -> list[tuple[Any, ...]]:
        return self.db.execute(sql, params or []).fetchall()

    def export_parquet(self, path: str | Path) -> None:
        """The runs table as Parquet, written beside `path` and renamed over it."""
        target = Path(path)
        tmp = target.with_name(f".{target.name}.tmp")
        target.parent.mkdir(parents=True, exist_ok=True)
        try:
            quoted = str(tmp).replace("'", "''")
            self.db.execute(
                f"COPY (SELECT * FROM runs ORDER BY run_id) TO '{quoted}' (FORMAT parquet)"
            )
            tmp.replace(target)
        finally:
            tmp.unlink(missing_ok=True)

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
