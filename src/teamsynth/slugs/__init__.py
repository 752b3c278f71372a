"""SLUGS's file formats: structured slugs, slugsin and JSON automata (nothing else)."""
