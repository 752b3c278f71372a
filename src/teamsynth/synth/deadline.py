"""The solve's limits: a `Budget` (see `teamsynth.budget`), under the name the engine uses.

The class lives below `slugs/` because the readers check it too; fixpoints, extraction and
the counterstrategy share the budget of the solve, which may be the whole command's.
"""

from __future__ import annotations

from teamsynth.budget import Budget as Deadline

__all__ = ["Deadline"]
