# Two walkers crossing in a corridor with a passing bay (13) above cell 22: they meet head on
# at 22 and 23; east has no pocket on its side, so west, though it has right of way, gives
# way into the bay and both complete.
name: corridor_bay
grid:
  map: |
    #########
    ####.####
    #.......#
    #########
agents:
  west: {capabilities: [walk], motion: omni, start: 19, patrol: [19, 25], others: avoid}
  east: {capabilities: [walk], motion: omni, start: 25, patrol: [25, 19], others: avoid}
