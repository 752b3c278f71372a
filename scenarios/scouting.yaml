# Case study 2: uncertain regions the quadcopter scouts for Digit.
name: scouting
grid:
  map: |
    #############
    #.......#...#
    #...........#
    #...#...#...#
    #...........#
    #.......#...#
    #############
  cell_size: 1.0
obstacle_types:
  door:      {action: push,  resolve_at: self}        # opened from the door cell itself
  uncertain: {action: sense, resolve_at: neighbours}  # sensed from a free N/E/S/W neighbour
hidden:
  - {cell: 34, type: uncertain, traversable: false}
  - {cell: 60, type: uncertain, traversable: true}
agents:
  quad:
    capabilities: [fly, sense]
    motion: omni
    start: 14
    patrol: [28, 58]
  digit:
    capabilities: [push, grab]
    motion: heading
    start: 71
    heading: E
    patrol: [41, 49]
