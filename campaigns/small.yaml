# A small campaign: 24 runs of generated four-room scenarios, about 15 s on two cores.
#   teamsynth campaign campaigns/small.yaml --db build/small.duckdb
#   teamsynth campaign report build/small.duckdb --plot build/small.png
name: small
scenarios:
  generate:                 # each parameter one value or a list (a variation)
    size: [7, 9]            # N x N grids, outer wall included
    rooms: 2x2              # four rooms, hidden doors and uncertain cells in the gaps
    fliers: 1               # omni agents that sense
    walkers: [1, 2]         # heading agents that push
seeds: 3                    # seeds 0, 1, 2 of each combination: other maps, other obstacles
repetitions: 1
run:                        # teamsynth simulate's settings, each a value or a list
  cycles: 1
  assign: [nearest, first]  # helper choice: shortest path, or first capable in order
  coordination: resynthesis
  max_ticks: 400
limits:                     # per run
  cpu_s: 60
  wall_s: 120
  memory_mib: 1024
