# Three agents at a doorway (22): two walkers crossing as in doorway.yaml, and a flier
# patrolling across the doorway above them. The flier and the walkers cannot collide
# (Scenario.collide), so the flier only watches them; the walkers resolve their crossing
# as two do, and all three complete.
name: doorway_three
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
  quad:  {capabilities: [fly], motion: omni, start: 12, patrol: [12, 32], others: avoid}
