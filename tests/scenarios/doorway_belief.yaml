# A walker and a flier crossing at a one-cell doorway (22), each patrolling from its room
# into the other, so both must pass. The flier flies low here: the scenario says the two can
# collide, over the capability rule. The walker sees the flier only within 4 cells in line of
# sight and believes it somewhere in the far room otherwise; the flier observes the walker.
name: doorway_belief
grid:
  map: |
    #########
    #...#...#
    #.......#
    #...#...#
    #########
agents:
  walker:
    capabilities: [walk]
    motion: omni
    start: 19
    patrol: [19, 25]
    others:
      flier:
        belief:
          radius: 4
          regions:
            west: [{from: [1, 1], to: [3, 3]}]
            door: [22]
            east: [{from: [1, 5], to: [3, 7]}]
  flier: {capabilities: [fly], motion: omni, start: 25, patrol: [25, 19], others: avoid}
collisions: {walker-flier: true}
