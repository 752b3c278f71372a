# Case study 2 as scenarios/scouting.yaml, with Digit modelling the quadcopter through belief
# (visibility radius 4, as in the paper): its spec takes the quadcopter's cell while in sight,
# else "out of sight, somewhere on the map". The quadcopter flies above Digit, so the two
# cannot collide (Scenario.collide) and it ignores Digit, as in the paper.
name: scouting-belief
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
    others:
      quad:
        belief: {radius: 4}
