# The thesis's calibration experiments and what they found (sections 4.10.1 and 4.10.2). The
# hand and the materials of kb/sim/physics.yaml are calibrated once on these, then used
# unchanged for everything else: `manip simcheck --calibrate` runs them in physics and prints
# them beside these figures.
kind: calibration

balls:                         # section 4.10.2: four foam balls on a table, by total surface area (in^2)
  - {area: 6.79, hands: 1}     # "Nexi could manipulate balls 1 and 2 with one hand,
  - {area: 11.522, hands: 1}
  - {area: 20.143, hands: 2}   #  but needed two hands for balls 3 and 4"
  - {area: 25.804, hands: 2}

reach:                         # section 4.10.2: hung flat on an adjustable hanging support, raised and lowered
  objects:                     # each object's vertical dimension D there (in)
    cylinder: 6
    ring_on_rope: 2
  fraction: 0.31               # "if at least 31% of D was within H, then successful manipulation was possible"
  tolerance: 0.10              # how far physics may land from it: 31 % +- 10 points

figure_4_20:                   # section 4.10.1, the training box: S of each grasp
  one_hand: 0                  # (a) "no way possible that this maneuver will successfully pick up the box"
  few_contacts: 1              # (b) two hands, "the small number of contact points"
  more_contact: 2              # (c) two hands, "more contact between her fingers and the object surface"
