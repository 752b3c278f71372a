# Two Digits (heading motion) crossing a one-cell doorway (45) between two 5x5 rooms, each
# patrolling from its room into the other. Each spec takes the teammate's motion for omni,
# so the strategies would walk head on and stop facing each other, where a stopped Digit,
# restarting only straight ahead, can never move again; the runtime stops them one cell
# short instead, and east gives way by turning off west's way into west's room, then goes
# on round to its target. On the way back each in turn goes first, turning round towards
# its target (nearer by its motion model though its cell is farther). Both complete.
name: doorway_digits
grid:
  map: |
    #############
    #.....#.....#
    #.....#.....#
    #...........#
    #.....#.....#
    #.....#.....#
    #############
agents:
  west: {capabilities: [walk], motion: heading, start: 41, heading: E, patrol: [41, 47], others: avoid}
  east: {capabilities: [walk], motion: heading, start: 47, heading: W, patrol: [47, 41], others: avoid}
