"""Live mode: the coordination layer as an event-driven service between robots and the
runtime's blocks (service.py), its transports (JSON lines, LCM), and a robot simulator to
test it against (robot_sim.py). Above the runtime, below the command line."""
