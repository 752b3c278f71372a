# Case study 1: a door that Digit opens and the quadcopter cannot.
name: door
grid:
  map: |
    #############
    #.......#...#
    #.......#...#
    #...#.......#
    #.......#...#
    #.......#...#
    #############
  cell_size: 1.0
obstacle_types:
  door:      {action: push,  resolve_at: self}        # opened from the door cell itself
  uncertain: {action: sense, resolve_at: neighbours}  # sensed from a free N/E/S/W neighbour
hidden:
  - {cell: 47, type: door}
agents:
  quad:
    capabilities: [fly, sense]
    motion: omni
    start: 14
    patrol: [54, 49]
  digit:
    capabilities: [push, grab]
    motion: heading
    start: 71
    heading: E
    patrol: [58, 28]
