"""Everything that writes to the terminal (besides click's own usage errors)."""
