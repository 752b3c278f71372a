"""Why a spec is unrealizable (issue 12): a locally minimal core of its guarantees and the
assumptions that core needs, each clause at its source line and, for a scenario, mapped to
what it came from; a sentence in the map's terms; the environment's winning play; and
sanity checks of the assumptions. Placed between synth (whose engine it reuses) and runtime
(whose operator-needed outcome carries an explanation)."""
