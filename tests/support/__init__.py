"""What the tests share and are not tests themselves: the scenario registry, the explicit GR(1)
oracle, random spec generators, the fake SLUGS, the backend contract, and CLI and trace checks."""
