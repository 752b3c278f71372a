"""What an agent sees of its teammates from where it stands: the inputs its controller is fed
and the trace's `observed` record, both from `AgentEncoding.input_values`' rule.

The environment moves first in the spec (compiler/belief.py): the input an agent's strategy
reads for its next move is what it sees of the teammates from the cell it stands on before
making that move, which is the `prev` of the state it moves to. So the run looks from the
agent's current cell, for the next move's inputs and for a new controller's start alike.
"""

from __future__ import annotations

from collections.abc import Mapping

from teamsynth.compiler.compile import AgentEncoding


def observed_inputs(encoding: AgentEncoding, cells: Mapping[str, int], here: int) -> dict[str, int]:
    """The input values of the teammates `encoding` models, from their true cells (by name),
    seen by the agent at `here`."""
    return encoding.input_values(cells, seen_from=here)


def observed_record(
    encoding: AgentEncoding, cells: Mapping[str, int], here: int
) -> dict[str, int | str] | None:
    """What the agent sees or believes of each teammate it models through belief, for the
    trace: the teammate's cell in sight, else its belief region's name; None when it models
    no one through belief (and the trace then says nothing)."""
    if not encoding.beliefs:
        return None
    record: dict[str, int | str] = {}
    for b in encoding.beliefs:
        value = b.observe(int(cells[b.other]), here)
        record[b.other] = value if value < b.first else b.regions[value - b.first].name
    return record
