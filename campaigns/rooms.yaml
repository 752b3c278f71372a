# Four-room maps with two doors and two uncertain cells (one of them a wall) in the gaps:
# does the team still finish, and which coordination mode copes better? 48 runs.
#   teamsynth campaign campaigns/rooms.yaml --db build/rooms.duckdb
#   teamsynth campaign report build/rooms.duckdb --plot build/rooms.png
name: rooms
scenarios:
  generate:
    size: [9, 13]
    rooms: 2x2
    doors: 2
    uncertain: 2
    blocked: 1            # of the uncertain cells, found to be a wall when sensed
    fliers: 1
    walkers: [1, 2]
seeds: 6
run:
  cycles: 1
  coordination: [resynthesis, assignable]
  max_ticks: 600
limits:
  cpu_s: 60
  wall_s: 120
  memory_mib: 1024
