"""Synthesis backends behind one interface, strategy extraction and the independent verifier."""
