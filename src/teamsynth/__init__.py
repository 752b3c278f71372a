"""teamsynth: correct-by-construction task planning for heterogeneous robot teams."""

__version__ = "0.1.0"
