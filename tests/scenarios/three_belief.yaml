# Three agents, a door and an uncertain region: two walkers (a pusher that opens doors and
# a walker that does not) and a flier that senses. The door (22) is on the flier's patrol,
# the uncertain region (20) on the walker's; the pusher patrols the east room and goes
# through the doorway only to open the door. Each walker models the other through belief
# (radius 4, three regions: the rooms and the doorway; they can collide), the flier
# watches neither.
name: three_belief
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
  - {cell: 20, type: uncertain, traversable: true}
agents:
  quad:   {capabilities: [fly, sense], motion: omni, start: 10, patrol: [10, 25]}
  pusher:
    capabilities: [push]
    motion: omni
    start: 34
    patrol: [34, 23]
    others:
      walker: &rooms
        belief:
          radius: 4
          regions:
            west: [{from: [1, 1], to: [3, 3]}]
            door: [22]
            east: [{from: [1, 5], to: [3, 7]}]
  walker:
    capabilities: [walk]
    motion: omni
    start: 19
    patrol: [19, 21]
    others:
      pusher: *rooms
