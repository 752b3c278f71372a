# Two fliers that avoid each other, one patrolling each half of an open room: their tasks
# never meet, yet each strategy may wait until the other reaches its own targets, and the
# extraction's least outputs stand still (issue 11: they stalled in a deadlock at tick 20).
# The progress-preferring choice among the strategy's moves lets both complete.
name: two_fliers
grid:
  map: |
    #############
    #...........#
    #...........#
    #...........#
    #############
agents:
  west: {capabilities: [fly], motion: omni, start: 14, patrol: [14, 42], others: avoid}
  east: {capabilities: [fly], motion: omni, start: 24, patrol: [24, 50], others: avoid}
