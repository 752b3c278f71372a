"""The runtime: a world, one controller per agent, and the paper's coordination layer."""
