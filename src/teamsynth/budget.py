"""Time and memory allowed to a piece of work, checked inside every long loop.

A command makes one `Budget` when it starts and makes it *active* around its work; the
readers, the compiler, the BDD building, the fixpoints and extraction all call
`current().check()` (or `advance()`) in their loops instead of taking a deadline argument
through every layer between the command and the loop (trio's cancel scopes work so too). The
budget also knows which phase runs, so a timeout names it and progress can show it.

The memory limit is the process's, as memory is: `memory_limit` sets it for a block; every
check compares the resident set with it, BDD managers made meanwhile get the headroom as
their ceiling, and the address-space limit (RLIMIT_AS) is lowered to a generous backstop for
an allocation between two checks.

This module sits beside `errors`, below every layer, because the readers use it too.
"""

from __future__ import annotations

import contextvars
import os
import resource
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from teamsynth.errors import MemoryLimitExceeded, SynthesisTimeout

#: how often (seconds) a check also reads the resident set and reports progress
LOOK_EVERY_S = 0.1
#: the address-space backstop sits this far above the memory limit: virtual memory (thread
#: stacks, malloc arenas, mapped libraries) runs well ahead of what is resident
_ADDRESS_SPACE_SLACK_MIB = 1024

_MIB = 2**20


class Budget:
    """A deadline `timeout` seconds from now (None: none), the phase running and its count.

    `progress` is called with a short description of the phase (and how far it got) when a
    phase starts and at most every LOOK_EVERY_S while it runs; `clock` is for tests; `phase`
    names the work outside any `running` block.
    """

    def __init__(
        self,
        timeout: float | None = None,
        progress: Callable[[str], None] | None = None,
        clock: Callable[[], float] = time.monotonic,
        phase: str = "starting",
    ):
        self.timeout = timeout
        self.progress = progress
        self.clock = clock
        self.at = None if timeout is None else clock() + timeout
        self.phase = phase
        self.note = ""  # what the phase is at, when it says so itself ("Z iteration 3")
        self._done = 0
        self._total: int | None = None
        self._unit = ""
        self._next_look = float("-inf")

    # --- what runs ---------------------------------------------------------------------------

    @property
    def doing(self) -> str:
        """The phase in words, e.g. 'parsing the slugsin (formula 120 of 9,000)'."""
        if self.note:
            return f"{self.phase} ({self.note})"
        if self._total is not None and self._done:
            return f"{self.phase} ({self._unit} {self._done:,} of {self._total:,})"
        return self.phase

    @contextmanager
    def running(self, phase: str, total: int | None = None, unit: str = "line") -> Iterator[None]:
        """Name the work inside the block (counted in `unit`s up to `total` by `advance`);
        the enclosing phase is named again afterwards."""
        saved = (self.phase, self.note, self._done, self._total, self._unit)
        self.phase, self.note, self._done, self._total, self._unit = phase, "", 0, total, unit
        self._report()
        self.check()
        try:
            yield
        finally:
            self.phase, self.note, self._done, self._total, self._unit = saved

    def noting(self, note: str) -> None:
        """Say where the phase is at, shown after its name ("Z iteration 3")."""
        self.note = note

    def counting(self, total: int, unit: str) -> None:
        """Count the rest of the phase in `unit`s, up to `total`, by `advance`."""
        self._done, self._total, self._unit = 0, total, unit

    def advance(self) -> None:
        """One more unit of the phase's count done, then a check."""
        self._done += 1
        self.check()

    # --- the limits --------------------------------------------------------------------------

    def check(self) -> None:
        """SynthesisTimeout past the deadline, MemoryLimitExceeded over the memory limit."""
        now = self.clock()
        if self.at is not None and now > self.at:
            raise SynthesisTimeout(f"timed out after {self.timeout:g} s while {self.doing}")
        if now >= self._next_look:
            self._next_look = now + LOOK_EVERY_S
            limit = _memory_limit_mib
            if limit is not None and resident_mib() > limit:
                raise memory_exceeded(self)
            self._report()

    def __call__(self) -> None:
        """The `timeout_check` that extraction and the counterstrategy call now and then."""
        self.check()

    def remaining(self) -> float | None:
        return None if self.at is None else max(self.at - self.clock(), 0.0)

    def within(
        self, timeout: float | None, progress: Callable[[str], None] | None = None
    ) -> Budget:
        """A budget for part of this work, ending at the earlier of this one's deadline and
        `timeout` from now; a timeout names whichever limit was reached."""
        part = Budget(None, progress or self.progress, self.clock, self.doing)
        part.timeout, part.at = self.timeout, self.at
        if timeout is not None:
            mine = self.clock() + timeout
            if part.at is None or mine < part.at:
                part.timeout, part.at = timeout, mine
        return part

    @contextmanager
    def active(self) -> Iterator[Budget]:
        """Make this the budget `current()` returns inside the block. A MemoryError there (an
        allocation refused by the address-space backstop) becomes MemoryLimitExceeded."""
        token = _current.set(self)
        try:
            yield self
        except MemoryError:
            raise memory_exceeded(self) from None
        finally:
            _current.reset(token)

    def _report(self) -> None:
        if self.progress is not None:
            self.progress(self.doing)


#: the budget of work done outside any active one: no deadline, the memory limit still holds
_UNLIMITED = Budget()
_current: contextvars.ContextVar[Budget] = contextvars.ContextVar("budget", default=_UNLIMITED)


def current() -> Budget:
    """The active budget (an unlimited one outside any), for loops to check."""
    return _current.get()


# --- memory ----------------------------------------------------------------------------------

_memory_limit_mib: int | None = None


def memory_limit_mib() -> int | None:
    return _memory_limit_mib


def resident_mib() -> float:
    """The process's resident set now (Linux), else its peak so far."""
    try:
        with open("/proc/self/statm", "rb") as f:
            pages = int(f.read().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / _MIB
    except (OSError, ValueError, IndexError):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _address_space_mib() -> float:
    """The process's virtual size now (Linux), else 0."""
    try:
        with open("/proc/self/statm", "rb") as f:
            pages = int(f.read().split()[0])
        return pages * os.sysconf("SC_PAGE_SIZE") / _MIB
    except (OSError, ValueError, IndexError):
        return 0.0


def physical_mib() -> int | None:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // _MIB
    except (OSError, ValueError):
        return None


def default_memory_limit_mib() -> int | None:
    """Half the physical memory: a spec too big for it fails, and the machine stays usable."""
    total = physical_mib()
    return None if total is None else total // 2


def headroom_bytes() -> int | None:
    """What the process may still allocate under the memory limit (None: no limit); at least
    a few MiB, so a fresh BDD manager can start and the next check can report the limit."""
    if _memory_limit_mib is None:
        return None
    return max(int((_memory_limit_mib - resident_mib()) * _MIB), 8 * _MIB)


def memory_exceeded(budget: Budget | None = None) -> MemoryLimitExceeded:
    work = budget or current()
    # outside any budget nothing names the phase ("while starting" would be wrong)
    doing = "" if work is _UNLIMITED else f" while {work.doing}"
    if _memory_limit_mib is None:
        return MemoryLimitExceeded(f"out of memory{doing}")
    return MemoryLimitExceeded(f"memory limit of {_memory_limit_mib} MiB reached{doing}")


@contextmanager
def watching_memory(mib: int | None) -> Iterator[None]:
    """Hold every check in the block to `mib` MiB resident (None: no limit)."""
    global _memory_limit_mib
    saved = _memory_limit_mib
    _memory_limit_mib = mib
    try:
        yield
    finally:
        _memory_limit_mib = saved


@contextmanager
def memory_limit(mib: int | None) -> Iterator[None]:
    """`watching_memory(mib)` plus the address-space backstop, both undone afterwards (a
    command run in-process, as in tests, leaves the process as it found it)."""
    with watching_memory(mib):
        if mib is None:
            yield
            return
        soft, hard = resource.getrlimit(resource.RLIMIT_AS)
        # above what is mapped already, so that only growth can reach it
        backstop = int((_address_space_mib() + 2 * mib + _ADDRESS_SPACE_SLACK_MIB) * _MIB)
        if hard != resource.RLIM_INFINITY:
            backstop = min(backstop, hard)
        lowered = soft == resource.RLIM_INFINITY or backstop < soft
        if lowered:
            resource.setrlimit(resource.RLIMIT_AS, (backstop, hard))
        try:
            yield
        finally:
            if lowered:
                resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
