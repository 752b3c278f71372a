# A true deadlock: two walkers that must pass each other in a corridor with no bay. Each
# objective is unrealizable only because of the other (alone, each is realizable), so the
# run ends at once in the deadlock outcome, naming why.
name: corridor
grid:
  map: |
    #########
    #.......#
    #########
agents:
  west: {capabilities: [walk], motion: omni, start: 10, patrol: [10, 16], others: avoid}
  east: {capabilities: [walk], motion: omni, start: 16, patrol: [16, 10], others: avoid}
