# What the three example receivers add to the shipped knowledge base, besides their descriptors
# (copied into kb/descriptors/agents/): a place in the room (kb/descriptors/room/lab.yaml:
# places and footprints) and a body for the simulation (kb/sim/physics.yaml: receivers). The
# thesis's three receivers keep the east wall; these stand by the others (docs/navigation.md
# draws the room). Sizes and places are ours.
room:
  places:
    shelf:       {position: [60, 8], facing: 90}      # on the south wall, facing north
    xylo_narrow: {position: [12, 112], facing: 0}     # by the west wall, north of Nexi's start, facing east
    child:       {position: [10, 24], facing: 0}      # by the west wall, south of Nexi's start, facing east
  footprints:
    xylo_narrow: 12   # its stand, like Xylo's
    child: 6          # half a child's 12 in shoulder breadth
physics:
  receivers:
    shelf:
      body: {}                                       # the shelf is all cavity (its floor a solid block under it)
    xylo_narrow:
      body: {stand: {box: [16, 16, 18]}, torso: {box: [8, 6, 12]}}   # Xylo's
    child:
      body: {torso: {cylinder: [6, 42]}}             # radius, height
      hands: {palm: [3, 4, 0.8], height: 14, gap: 6, reach: 10, max_reach: 18, support: 8, squeeze: 2, palm_mass: 0.5}
