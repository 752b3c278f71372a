# Case study 1 as scenarios/door.yaml, with Digit modelling the quadcopter through belief
# (visibility radius 4, as in the paper): its spec takes the quadcopter's cell while in sight,
# else "out of sight, somewhere on the map". The quadcopter flies above Digit, so the two
# cannot collide (Scenario.collide) and it ignores Digit, as in the paper.
name: door-belief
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
    others:
      quad:
        belief: {radius: 4}
