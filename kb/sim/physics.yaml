# Physical properties for the PyBullet check (sim_check/, issue 5). The thesis gives no masses
# or friction: these are our estimates for its foam, cardboard, rope and vinyl objects
# (docs/decisions.md). Lengths in inches, masses in pounds, forces in pounds-force, times in
# seconds; sim_check/units.py converts them to SI once.
kind: physics

simulation:
  timestep: 0.004166667        # 240 Hz, PyBullet's default
  solver_iterations: 50
  settle_time: 1.0             # the scene settles this long before and after the strategy
  rest_speed: 0.5              # in/s: after the strategy the object is watched until it is this slow (at rest) ...
  max_settle_time: 6           # ... or this many seconds have passed
  unstable_speed: 400          # in/s: anything faster has flown off (an unstable simulation)

meshes:                        # coarser facets than the geometry layer's: collision cost grows with hull vertices
  cylinder_sections: 20
  sphere_subdivisions: 2
  torus_sections: [24, 8]

materials:                     # effective densities (lb/in^3) of the bodies as built (hollow or inflated ones included)
  foam:      {density: 0.0011, friction: 0.9, rolling_friction: 0.002, restitution: 0.05}   # about 1.9 lb/ft^3
  cardboard: {density: 0.0006, friction: 0.6, rolling_friction: 0.002, restitution: 0.05}  # the hollow 14x9x10 in box: 0.76 lb
  rope:      {density: 0.02,   friction: 0.9, rolling_friction: 0.002, restitution: 0.0}
  vinyl:     {density: 0.00004, friction: 0.8, rolling_friction: 0.01, restitution: 0.3}   # the inflated 36 in ball: 1 lb
  support:   {density: 0,      friction: 0.7, rolling_friction: 0.002, restitution: 0.05}   # static
  hand:      {density: 0.01,   friction: 1.0, rolling_friction: 0.002, restitution: 0.0}

hands:                         # Nexi's U-shaped hands (section 2.2.1, Figure 4-17)
  palm: [4.1, 4.1, 0.6]        # width, height, thickness of the palm plate
  finger_length: 2.5           # the U's fingers, along the palm's normal
  finger_thickness: 0.5
  drive_force: 40              # lbf: the force limit of the constraint that drives each hand
  press_force: 6               # lbf a palm pushes with while two press an object between them (they hold by friction)
  grip_force: 25               # lbf a closed power grab can hold before it slips
  speed: 12                    # in/s
  rise: 6                      # in: an upward extension (step 2) rises this far to the grasp, from below it
  push_distance: 2             # in: Push and Collect's push across the support (Table 4.2, maneuver 1)
  push_tilt: 15                # degrees: a pushed object turned further than this tipped instead of sliding
  reach: 32                    # in from the shoulder the hands can reach horizontally

rope:
  link_length: 2               # ropes are chains of capsules this long, joined at their ends

noise:                         # perception noise (section 4.6.1: motion capture, hand markers)
  object_position: 0.12        # in, standard deviation of the object's reported position
  hand_position: 0.6           # in, standard deviation of where a hand lands

receiver_capabilities:         # how each capability is built (sim_check/receivers.py), where a receiver's entry does not say
  cavity: {wall: 0.5}                                      # the walls and floor round a descriptor's cavity_opening
  arms:   {height: 26, length: 18, tip_diameter: 2}        # rods arm_gap apart, from the body's front face, a ball at each end
  rods:   {height: 26, length: 18, tip_diameter: 2}        # one rod of its own, for a receiver with rods but no arms
  hands:  {palm: [4, 6, 1], height: 20, gap: 8, reach: 14, max_reach: 26, grip_force: 15}   # reach: where the palms wait; max_reach: how far they come to an object; grip_force: lbf the hands hold

receivers:                     # each receiver's body, stacked from the floor, depth along its front first (sizes the thesis does not give: our choice)
  xylo:                        # Xylo (22 in) on its 18 in support; its arms leave the torso's front face
    body: {stand: {box: [16, 16, 18]}, torso: {box: [8, 6, 12]}}
  human:
    body: {torso: {cylinder: [8, 60]}}   # radius, height
  bin: {}                      # the bin is all cavity

hanging_support:               # a hanging support holds the object by a clip from above (Figure 2-8a, b: the thesis does not say how)
  release_force: 4             # lbf: the clip lets go when the object is pulled down this much harder than its weight; pulled up, it holds
                               # (the thesis's hands retract downward to take an object off a hanging support, Tables 6.2 and 6.4)

scene:                         # how the experimenter sets a scene up
  edge_inset: 2                # in: on a support wider than the object, its nearest point is this far in from the edge Nexi approaches

robot:                         # a simplified Nexi: a mobile base and two hands
  base_radius: 10
  base_height: 36
  shoulder_height: 40
  shoulder_width: 14
  approach_distance: 22        # from the object's centre to the base's centre when grasping
  delivery_distance: 18        # the least distance from the receiver's target to the base's centre
  lift: 5                      # how far a retraction lifts (or lowers) the object

tap:                           # Figure 4-7's tap (sim_check/tap.py). The thesis describes the tap only by what it does
                               # (an upright cylinder knocked over, a flat one rolled): these are our estimates.
  height_fraction: 0.75        # of the object's height, above its lowest point: 1.5 r on a lying cylinder, its centre of percussion
  speed: 24                    # in/s: topples an upright foam body 4 ft tall whose tipping angle is under 15-17.5 deg, 2 ft tall under 17.5-20 (rule 30: 15)
  stroke: 1                    # in the fingertip travels past the surface before it withdraws
  approach: 2                  # in from the surface the fingertip starts
  finger_radius: 0.5           # in: the fingertip, a sphere
  finger_mass: 1               # lb: the fingertip and the arm behind it
  finger_force: 20             # lbf: the force limit of the fingertip's drive
  observe_time: 3              # s the object is watched after the tap (less if it comes to rest or falls off)
  rest_speed: 0.5              # in/s: slower than this for a quarter second is at rest
  topple_tilt: 45              # degrees: tipped further than this (not counting turning about a round axis) is toppled
  roll_distance: 1             # in: a roll travels at least this far ...
  roll_turn: 60                # degrees: ... turning at least this much about the object's own axis
  fall_drop: 2                 # in: a lowest point this far below where it rested has fallen off the support

training:                      # manip train --sim: self-exploration of the Appendix A scenes (sim_check/exploration.py)
  trials: 3                    # per scene and step value, each with its own seeded perception noise (section 4.10: "three times")
  hold: 1.0                    # s the object is held still after the retraction before it is judged
  slip_distance: 0.75          # in: the held part moving further than this in the hand is instability, S = 1 ...
  slip_angle: 10               # degrees: ... as is turning further than this
  workers: 2                   # processes the trials run in (this machine has 2 cores); --workers overrides

agreement:                     # manip simcheck --all: the rejections physics does not judge, and why
  unjudged:                    # an entry may name a term the rejection's detail holds, and a support_type
    - label: constraint(5)
      why: a social criterion (Table 3.3, a handle left for the human to take); physics reports only whether the human's hands hold the object
    - label: criterion(receiver_approach)
      detail: social(front_approach)
      why: a social criterion (section 4.6.2, humans are approached from the front); physics reports only whether the delivery is made
    - label: criterion(receiver_approach)
      why: a wording (Table 4.1, section 6.2.2) - the receiver's stated approach, 'any direction' for a receptacle; the rejected value names no motion that could fail
    - label: criterion(extension_direction)
      why: a wording (Tables 4.1, 6.1-6.4) - the arm animation played before the grasp, forward to an object on a surface, upward to a hung one; the simulation rises to the grasp from below for 'upward', which reaches a tall object on a surface as well
    - label: criterion(approach_equivalence)
      why: a wording (Appendix B) - 'any direction' when the approach does not matter, front or side when it does; the rejected value names the same motion as the kept one
