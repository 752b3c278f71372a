# Three walkers that all avoid each other at a doorway (22): west and east cross as in
# doorway.yaml, and north patrols from the west room's top row to the east room's. Each
# spec assumes its two teammates leave its side infinitely often (compiler/compile.py,
# _apart_lines); before that, two teammates could take turns in the doorway for ever and
# every spec was unrealizable at tick 0. The walkers give way to each other at the doorway
# and all three complete.
name: three_walkers
grid:
  map: |
    #########
    #...#...#
    #.......#
    #...#...#
    #########
agents:
  west:  {capabilities: [walk], motion: omni, start: 19, patrol: [19, 25], others: avoid}
  east:  {capabilities: [walk], motion: omni, start: 25, patrol: [25, 19], others: avoid}
  north: {capabilities: [walk], motion: omni, start: 10, patrol: [10, 16], others: avoid}
