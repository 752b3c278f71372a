# Three agents and two obstacles (issue 10, finding 4): a door only the pusher opens on the
# quadcopter's patrol, and an uncertain region on the pusher's, which turns out a wall.
name: three_agents
grid:
  map: |
    #########
    #...#...#
    #.......#
    #...#...#
    #########
obstacle_types:
  door:      {action: push,  resolve_at: self}
  uncertain: {action: sense, resolve_at: neighbours}
hidden:
  - {cell: 22, type: door}
  - {cell: 20, type: uncertain, traversable: false}
agents:
  quad:   {capabilities: [fly, sense], motion: omni, start: 19, patrol: [19, 25]}
  pusher: {capabilities: [push], motion: omni, start: 28, patrol: [28, 21]}
  scout:  {capabilities: [sense], motion: omni, start: 34, patrol: [34, 16]}
