# Two walkers crossing a one-cell doorway (22) between two rooms, each patrolling from its
# room into the other: each strategy waits for the other to pass first, so the first in the
# scenario's order goes first and the other gives way into its room.
name: doorway
grid:
  map: |
    #########
    #...#...#
    #.......#
    #...#...#
    #########
agents:
  west: {capabilities: [walk], motion: omni, start: 19, patrol: [19, 25], others: avoid}
  east: {capabilities: [walk], motion: omni, start: 25, patrol: [25, 19], others: avoid}
