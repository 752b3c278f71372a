# Case study 3 (also the hardware experiment): an uncertain region, then a door.
name: chain
grid:
  map: |
    #############
    #...#...#...#
    #...#...#...#
    #...........#
    #...#...#...#
    #...#...#...#
    #############
  cell_size: 1.0
obstacle_types:
  door:      {action: push,  resolve_at: self}        # opened from the door cell itself
  uncertain: {action: sense, resolve_at: neighbours}  # sensed from a free N/E/S/W neighbour
hidden:
  - {cell: 43, type: uncertain, traversable: true}
  - {cell: 47, type: door}
agents:
  quad:
    capabilities: [fly, sense]
    motion: omni
    start: 49
    patrol: [22, 76]
  digit:
    capabilities: [push, grab]
    motion: heading
    start: 58
    heading: E
    patrol: [41, 45]
