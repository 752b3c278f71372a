"""What a clause's Origin means, in a few words (the terminal's and the JSON's "meaning")."""

from __future__ import annotations

from teamsynth.compiler.gr1 import Origin


def meaning(o: Origin) -> str:
    facing = f" facing {o.heading}" if o.heading else ""
    targets = " and ".join(map(str, o.targets))
    match o.kind:
        case "start":
            return f"{o.agent} starts at {o.cell}{facing}"
        case "motion":
            return f"{o.agent}'s motion rule at cell {o.cell}{facing}"
        case "obstacle":
            what = "a known wall" if o.detail in ("", "obstacle") else o.detail
            return f"{o.agent} keeps out of {o.cell} ({what})"
        case "objective":
            return f"{o.agent}'s objective: {o.detail} {targets}".rstrip()
        case "collision":
            return f"{o.agent} never moves where {o.other} moves to"
        case "memory":
            return f"{o.agent}'s memory of its last cell (for belief)"
        case "teammate start":
            return f"{o.other} starts at {o.cell}"
        case "teammate motion":
            return (
                f"{o.other}'s motion from cell {o.cell}"
                if o.cell is not None
                else (f"{o.other}'s motion as {o.agent} believes it")
            )
        case "teammate obstacle":
            return f"{o.other} keeps out of {o.cell}"
        case "teammate collision":
            if o.detail:
                return f"{o.other} and {o.detail} never move onto one cell"
            return f"{o.other} never moves onto {o.agent}"
        case "teammate target":
            return f"{o.other} keeps entering {targets} (unless {o.agent} is in the way)"
        case "apart":
            return f"infinitely often none of {o.detail} is next to {o.agent}"
    return o.kind
