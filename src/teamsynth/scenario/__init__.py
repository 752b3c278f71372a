"""Scenarios: a grid world, obstacle types, the hidden actual world and a team of agents."""
