# Case study 3 as scenarios/chain.yaml, with Digit modelling the quadcopter through belief
# (visibility radius 4, as in the paper): its spec takes the quadcopter's cell while in sight,
# else "out of sight, somewhere on the map". The quadcopter flies above Digit, so the two
# cannot collide (Scenario.collide) and it ignores Digit, as in the paper.
name: chain-belief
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
    others:
      quad:
        belief: {radius: 4}
