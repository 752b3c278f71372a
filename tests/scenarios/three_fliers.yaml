# Three fliers that all avoid each other in an open room, their patrols crossing in the
# middle (issue 11: three avoiding agents were unrealizable at tick 0, since two teammates
# could take turns in an agent's way for ever). With the assumption that the teammates
# leave an agent's side infinitely often, all three complete.
name: three_fliers
grid:
  map: |
    #######
    #.....#
    #.....#
    #.....#
    #######
agents:
  a: {capabilities: [fly], motion: omni, start: 8, patrol: [8, 26], others: avoid}
  b: {capabilities: [fly], motion: omni, start: 12, patrol: [12, 22], others: avoid}
  c: {capabilities: [fly], motion: omni, start: 15, patrol: [15, 19], others: avoid}
