# Two Digits (heading motion) crossing a one-cell doorway (22) between two 3x3 rooms, each
# patrolling from its room into the other. The rooms are too small for the moves each
# strategy allows: each spec takes the teammate's motion for omni, and a Digit that enters a
# corner cell must turn at once, into a side cell the teammate could take first, so each
# target is a state its winning set refuses while the teammate is near, and both wait. After
# three ticks in which no one moved, one is held still where it stands (resynthesized to
# wait, modelling no one) and the other resynthesized to pass it as a blocked cell: with its
# own objective where that is realizable, else to reach its next target only. Each goal the
# passer reaches, both are resynthesized back to their own specs, and the hold ends where
# both are realizable; a passer that could only reach its target, not released there, is
# held in turn where it can restart, and the other passes it. Both complete.
name: doorway_digits_small
grid:
  map: |
    #########
    #...#...#
    #.......#
    #...#...#
    #########
agents:
  west: {capabilities: [walk], motion: heading, start: 19, heading: E, patrol: [19, 25], others: avoid}
  east: {capabilities: [walk], motion: heading, start: 25, heading: W, patrol: [25, 19], others: avoid}
