# The research room (section 2.5): 15 ft x 12 ft, tracked by motion capture; where Nexi starts,
# where each support and receiver stands, and what Nexi's A* navigation planner (section 4.7)
# needs. The thesis gives none of these numbers: each is our choice (docs/decisions.md,
# "Navigation (issue 5)"; docs/navigation.md draws the layout).
#
# Frame: x along the 15 ft wall, y along the 12 ft wall, origin in a corner, inches. Directions
# are degrees counter-clockwise from +x (0 = east, 90 = north, 180 = west, 270 = south).
# A place's `facing` is the direction its front faces; a descriptor's front is its -y side
# (the table's leg_front_* legs are at -y), so a footprint is turned by facing + 90 degrees.
kind: room
name: lab
label: the research room (section 2.5)
size: [180, 144]                                  # 15 ft x 12 ft
robot_start: {position: [24, 72], heading: 0}     # Nexi waits by the west wall, halfway along it, facing the room

places:
  # The supports stand in the middle of the room, one line 88 in from the west wall, all facing
  # Nexi's start (west); only the scene's own support is there in a scene (one object, one
  # support), so their places need not be far apart.
  floor:      {position: [88, 66], facing: 180}   # the object's spot on the floor
  table:      {position: [88, 106], facing: 180}  # its 48 in side faces west; north of it only 14 in are left, too narrow for Nexi
  post:       {position: [88, 30], facing: 180}
  hang_large: {position: [116, 48], facing: 180}  # the hanging frames are not obstacles (section 4.7)
  hang_small: {position: [116, 84], facing: 180}
  # The three receivers stand along the east wall, 24 in from it, facing the room (west); all
  # three are in every scene (section 2.5) and all three are obstacles (section 4.7).
  human:      {position: [156, 116], facing: 180}
  xylo:       {position: [156, 72], facing: 180}
  bin:        {position: [156, 28], facing: 180}  # its 24 in x 18 in opening (agents/bin.yaml) is its footprint
  nexi:       {position: [24, 128], facing: 270}  # a robot as receiver (section 7.3.2), only when asked: in the north-west corner, facing south
  maddox:     {position: [54, 128], facing: 270}  # beside it

footprints:
  human: 9      # half an adult's 18 in shoulder breadth
  xylo: 12      # its stand, which also covers its arms held 22 in apart
  nexi: 10      # a robot's base (kb/sim/physics.yaml robot.base_radius)
  maddox: 10

navigation:
  grid_step: 3              # in: a 53 x 41 grid over where Nexi's centre may go; one route plans in 25-100 ms
  robot_radius: 12          # Nexi's base, about 24 in across; obstacles (and the walls) are inflated by it
  approach_distance:        # from the target's centre to Nexi's centre on arrival
    object: 40              # clears the table's 48 in side (24 + 12 in) with 4 in to spare, so the side approach exists
    receiver: 32            # clears the bin's corners (15 + 12 in) from any direction; 11 in between Nexi and a human
