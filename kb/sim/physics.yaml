# Physical properties for the PyBullet check (sim_check/, issue 5). The thesis gives no masses
# or friction: these are our estimates for its foam, cardboard, rope and vinyl objects
# (docs/decisions.md). Lengths in inches, masses in pounds, forces in pounds-force, times in
# seconds; sim_check/units.py converts them to SI once.
kind: physics

simulation:
  timestep: 0.004166667        # 240 Hz, PyBullet's default
  solver_iterations: 100       # was 50: a 1 lbf finger squeeze on a 1 g foam ball converges at 100 (measured), not at 50
  residual_threshold: 0.001    # the solver stops early once its residual is this small (PyBullet's default 1e-7): the same verdicts, 1.7x faster with two hands pressing the box (measured)
  settle_time: 1.0             # the scene settles this long before and after the strategy
  rest_speed: 0.5              # in/s: after the strategy the object is watched until it is this slow (at rest) ...
  max_settle_time: 6           # ... or this many seconds have passed
  steadied_damping: 5.0        # 1/s: before the strategy the experimenter steadies the object (a rope hung from the clip swings below it) ...
  steadied_speed: 0.02         # in/s: ... until it is this slow (a swinging object is slow at each end of its swing: the damping makes those moments rare); PyBullet's own damping (0.04/s) applies again from the first step
  unstable_speed: 400          # in/s: anything faster has flown off (an unstable simulation)
  least_body_mass: 0.0018      # lb (0.82 g): a rigid body of the object lighter than this is simulated this heavy. The fingers' 1 lbf squeeze on a much lighter one does not converge in the solver's 100 iterations: they sink into it and squirt it out (a 0.32 g hollow lego brick shot 6 in across the table, and at 0.4 g; held from 0.5 g). Just below the lightest calibration ball (0.83 g, held steadily), so nothing calibrated changes; every shipped object weighs 6.8 g or more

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
  palm: [4.1, 4.1, 0.6]        # width, height, thickness of the palm plate: a square of area P = 16.92 in^2 (the fingers spread flush with its sides)
  finger_length: 2.5           # the U's fingers, along the palm's normal: deep enough to take the 2 in tube of the ring on rope with 0.5 in to spare
  drive_force: 40              # lbf: the force limit of the constraint that drives each hand (the arm)
  press_force: 10              # lbf a palm (or the fingertips) presses with: holds the 4.7 lb training box between two hands at rubber-on-cardboard friction 0.33 (2 x 0.33 x 10 = 6.6 lbf)
  speed: 12                    # in/s
  rise: 6                      # in: an upward extension (step 2) rises this far to the grasp, from below it
  push_distance: 2             # in: Push and Collect's push across the support (Table 4.2, maneuver 1)
  push_tilt: 15                # degrees: a pushed object turned further than this tipped instead of sliding
  support_clearance: 0.03      # in: a hand that presses (or pushes) an object resting on a surface keeps its lower edge this far above it, as low as it can without dragging on it: a thin member lying on the table (a 0.5 in rope) is then pressed across its middle, not above it
  press_shift: 0.5            # in: two hands may press this far above or below the height they aim at, to lie whole inside H (Figure 4-16b's mid-height; the reasoner's grasp_margin); farther, the press is out of reach
  landing_depth: 0.25          # in: where an object stands out most toward a hand pressing it: its points within this of its extent that way (a rubber pad gives this much; a vertex alone is not where a pad rests); where a press aimed at the middle would meet it at a slant, the fingertips land there (sim_check/execute.py _land_fingertips). The reasoner's press_contact_depth is the same reading
  landing_inset: 0.25          # in: a fingertip's end or the palm meets a place squarely only this far inside its edges (a corner of a pad on it slips off); our choice
  grip_depth: 1.0              # in: a one-hand grab from above whose palm stops short of the member (so that the fingers stay above the surface it rests on) still needs the fingers this far down its sides (or down half its depth, if thinner); a guess of ours: the pads' middle reaches the member
  reach: 32                    # in from the shoulder the hands can reach horizontally
  scoop_tilt: 20               # degrees a scoop's palms dip toward the object (a V between them: what rides up onto them rolls to the middle); our choice
  scoop_gap: 0.5               # in: a scoop's palms slide in under the object to this far from its centre line
  scoop_force: 1.0             # lbf: each palm of a scoop stops where it pushes the object harder than this; our choice
  scoop_ease: 0.1              # in: then each palm eases back this far, so that it bears what lies on it and squeezes nothing (a squeeze is a press, Bimanual Smash); our choice
  toss:                        # a toss (Figure 4-4a): the open palms flick up faster than gravity follows (about 4 g at the stop), then draw apart; our choice
    rise: 3                    # in
    speed: 60                  # in/s
    acceleration: 1500         # in/s^2
  # the contact-only hand of sim_check/hand.py (docs/sim-check.md, "The hand")
  finger_height: 1.5           # in: each side of the U is a finger this wide (along the palm's height): tall enough that the pads' contact holds a ring by its rim against its lever (the ring on rope, 0.6 lbf in: Figure 4-18c), short enough to straddle the box's handle tube curved round a 2.5 in hole (fingers as tall as the palm could not)
  opening: 2.2                 # in between the finger pads fully open: the balls' split holds for 1.75-2.25 in (at friction 0.5); near its top, so the ring on rope's 2 in tube fits the U (Table 4.3 c holds it by its ring)
  finger_force: 1.0            # lbf each finger squeezes with: holds the ring on rope at its rim against its 0.6 lbf in lever at friction 0.5 (2 mu F r = 1 lbf in); more and the 100-iteration solver cannot squeeze a 1 g ball steadily (measured)
  finger_speed: 1              # in/s the fingers close and open at (closing faster drives a finger into a light object before the solver stops it)
  acceleration: 48             # in/s^2 (1.2 m/s^2, a deliberate human reach): a 5 in lift at the 12 in/s speed, minimum-jerk, peaks at 47
  palm_mass: 0.11              # lb (50 g): the drive carries the hand; light, so the contact solver sees no huge mass ratios
  finger_mass: 0.011           # lb (5 g) each: light fingers keep the solver's mass ratios with 1-10 g foam balls small
  friction: 0.55               # the rubber's (Bullet multiplies: 0.50 with foam, 0.33 with cardboard), from the balls: a 2.0 in U envelops ball 2 and must not pinch ball 3 (pinch angle 37.8 deg: needs foam friction < 0.78); at 0.5 the split holds for openings 1.75-2.25. (materials.hand is the tap's fingertip)
  spinning_friction: 0.05      # in: torsional friction of a rubber pad's contact patch (about 0.1 in across)
  contact_stiffness: 30000     # N/m: rubber-covered pads (a 10 lbf press sinks 0.06 in); a compliant contact also lets the solver squeeze 1 g balls without driving through them
  contact_damping: 30          # N s/m
  gear_erp: 0.2                # the gear constraint's drift correction per step (it keeps the fingers centred)
  confined: whole_hand         # what H confines: every point of the hand, fingertips included (the arc of Figure 4-15 ends at the end effectors' ends)
rope:
  link_length: 2               # ropes are chains of capsules this long, joined at their ends
  damping: 1.0                 # 1/s: a rope's internal friction, which a chain of frictionless joints lacks, as damping of each link's motion

noise:                         # perception noise (section 4.6.1: motion capture, hand markers)
  object_position: 0.12        # in, standard deviation of the object's reported position
  hand_position: 0.6           # in, standard deviation of where a hand lands

receiver_capabilities:         # how each capability is built (sim_check/receivers.py), where a receiver's entry does not say
  cavity: {wall: 0.5}                                      # the walls and floor round a descriptor's cavity_opening
  arms:   {height: 26, length: 18, tip_diameter: 2}        # rods arm_gap apart, from the body's front face, a ball at each end
  rods:   {height: 26, length: 18, tip_diameter: 2}        # one rod of its own, for a receiver with rods but no arms
  hands:  {palm: [4, 6, 1], height: 20, gap: 8, reach: 14, max_reach: 26, support: 20, squeeze: 3, pinch_inset: 0.5, palm_mass: 1}   # reach: where the palms wait; at the hand-over the lower palm holds up to support lbf, the upper presses with squeeze lbf (a human's light grip); palms pinching from two sides may shift across until the places they press lie pinch_inset inside their edges, to clear the giver's hand (our choice: a person takes what a hand holds by the parts that stand out of it)
  grasping: {reach: 20, height: 34, bears: 0.9}            # a robot receiver (section 7.3.2): the hand-over point, reach in front of its base at height; the giver lets go once the receiver's contacts bear this share of the object's weight

receivers:                     # each receiver's body, stacked from the floor, depth along its front first (sizes the thesis does not give: our choice)
  xylo:                        # Xylo (22 in) on its 18 in support; its arms leave the torso's front face
    body: {stand: {box: [16, 16, 18]}, torso: {box: [8, 6, 12]}}
  human:
    body: {torso: {cylinder: [8, 60]}}   # radius, height
  bin: {}                      # the bin is all cavity
  nexi:                        # a robot as receiver: its base, as robot.base_radius and base_height
    body: {base: {cylinder: [10, 36]}}
  maddox:
    body: {base: {cylinder: [10, 36]}}

hanging_support:               # a hanging support holds the object by a clip's jaws from above, as it hangs: it neither moves nor turns in them (Figure 2-8a, b: the thesis does not say how)
  release_force: 0.5           # lbf: the clip lets go when the object is pulled down this much harder than its weight (less than one hand's 1 lbf grip can pull); pulled up, it holds
  pull_time: 0.1               # s the pull must last: a press's jolts, and the clip's force swinging both ways as hands push the object up against it, do not open it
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
  retract_follow: 0.1          # a retraction goes on (lift after lift) only while some point of the object follows the hands by at least this share of a lift (our choice; the held part follows, a rope bending below the clip included)
  back_away: 12                # in: after the hands are back at rest, a robot whose hands still touch the delivered object (one larger than its reach) backs away from it, at most this far (our choice)
  hold_still: 2                # s: over the receiver the hands hold still until the object is at rest (a part dangling from what they hold still swings from the carry), at most this long, before the receiver takes it (our choice)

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
    - label: constraint(2)
      why: a rule of the repertoire (Table 3.3, the manipulator may not rotate the object, so no regrasp) - in physics a ring released off the centre of mass swings the object round under it, which the rule forbids rather than fails
    - label: criterion(regrasp_presents_a_handle)
      why: the regrasp's purpose (Figure 3-1, a handle turned toward the receiver who takes it by one); physics reports only whether the turned object is delivered, which it is into a bin as well
    - label: criterion(receiver_approach)
      detail: social(front_approach)
      why: a social criterion (section 4.6.2, humans are approached from the front); physics reports only whether the delivery is made
    - label: criterion(receiver_approach)
      why: a wording (Table 4.1, section 6.2.2) - the receiver's stated approach, 'any direction' for a receptacle; the rejected value names no motion that could fail
    - label: criterion(extension_direction)
      why: a wording (Tables 4.1, 6.1-6.4) - the arm animation played before the grasp, forward to an object on a surface, upward to a hung one; the simulation rises to the grasp from below for 'upward', which reaches a tall object on a surface as well
    - label: criterion(approach_equivalence)
      why: a wording (Appendix B) - 'any direction' when the approach does not matter, front or side when it does; the rejected value names the same motion as the kept one
