# The authors' variant of case study 1 with two rooms of even width.
name: door-even
grid:
  map: |
    #############
    #.....#.....#
    #.....#.....#
    #...........#
    #.....#.....#
    #.....#.....#
    #############
  cell_size: 1.0
obstacle_types:
  door:      {action: push,  resolve_at: self}        # opened from the door cell itself
  uncertain: {action: sense, resolve_at: neighbours}  # sensed from a free N/E/S/W neighbour
hidden:
  - {cell: 45, type: door}
agents:
  quad:
    capabilities: [fly, sense]
    motion: omni
    start: 66
    patrol: [28, 48]
  digit:
    capabilities: [push, grab]
    motion: heading
    start: 72
    heading: E
    patrol: [60, 36]
