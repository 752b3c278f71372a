"""One measured child process (teamsynth.campaign.child, where campaign runs take theirs):
its output, wall time, and CPU time and peak RSS from its own rusage (os.wait4), killed when
it runs past a wall-time limit.

Shared by every part of the bench (corpus and grid workers, the scale runs, SLUGS side by
side), so that every figure is taken the same way.
"""

from teamsynth.campaign.child import Child, run_child

__all__ = ["Child", "run_child"]
