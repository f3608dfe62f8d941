# Numeric parameters of the knowledge base. Lengths in inches, areas in in^2, angles in degrees.
# `geometry` drives the mesh computations in engine/geometry.py; `reasoning` reaches clingo
# as param(Name, Value) facts, every value scaled to an integer in thousandths
# (a length of 23 in becomes 23000, an angle of 5 degrees becomes 5000).
kind: parameters

limits:                        # a knowledge base with user rule files (--rules, --pack) is grounded first in a child
  grounding_seconds: 120       # process under these (engine/limits.py): a rule that makes too many atoms ends with a
  grounding_memory_mb: 4096    # message naming the rule files, not minutes of swapping and a MemoryError

geometry:
  cylinder_sections: 64        # facets around cylinders and half cylinders
  sphere_subdivisions: 5       # icosphere subdivisions
  torus_sections: [64, 32]     # around the ring, around the tube
  tilt_degrees: 5              # perturbation a resting object must survive (rule 28)
  tilt_directions: 8           # horizontal directions tried
  roll_tilt_degrees: 20        # tilt used to tell rolling (neutral) from rocking
  contact_band: 0.02           # points this close to the lowest point are in contact
  min_flat_face_area: 1.0      # smaller planar facets are not "flat faces"
  flat_face_sharp_share: 0.75  # ... and a planar facet is a flat face only if this share of its perimeter is a sharp edge
  press_contact_depth: 0.25   # in: two hands pressing an object meet its points this close to its extent toward each (rubber pads give; a vertex alone is not where a pad rests)
  face_down_degrees: 2.0       # a flat face within this angle of straight down rests flat on a surface (rule 6)
  vertical_member_degrees: 30.0  # a flexible member within this angle of the vertical hangs vertically
  part_centre_offset: 1.0      # in: a part whose centre is within this of the centre of mass on every axis sits at the centre, not on a side
  part_end_tolerance: 0.05     # in: a part reaching within this of the object's top (bottom) is at its top (bottom)
  hang_over_com_horizontal: 0.5  # in: hung from a part whose centre is within this of the vertical through the centre of mass ...
  hang_over_com_height: 1.0    # in: ... and at least this far above it, the object stays as it is
  default_orientations:        # extrinsic x-y-z rotations (degrees) from the model frame,
    flat: [0, 0, 0]            # which is the flat orientation, z up
    upright: [0, 90, 0]
    upside_down: [180, 0, 0]

reasoning:
  stability_tolerance: 0.01    # a restoring lever arm above -this is stable (rule 28)
  roll_tolerance: 0.02         # a centre-of-mass rise below this under roll_tilt is rolling
  topple_degrees: 15           # a tap tips over objects whose tipping angle is below this
  large_object_dimension: 24   # objects this long or longer use the large hanging support
  thin_ratio: 0.05             # thickness / length at or below this makes a 2D polygon
  narrow_top_area: 20          # a surface support with a smaller top is a pedestal
  xylo_lay_margin: 1           # L must exceed Xylo's arm gap by this (section 4.9.3)
  reach_fraction: 0.31         # share of D that must lie inside H (section 4.9.1)
  finger_thickness: 1         # a finger in a ring's hole leaves the hole this much narrower
  press_friction: 0.33        # friction of the hands' rubber on the object (cardboard, the least of the shipped materials): the cone a press must meet the object within
  min_press_height: 1         # faces thinner than this cannot be pressed off a surface
  retract_lift: 5             # how far a retraction lifts (or lowers) the object off its support (as the simulation's robot.lift)
  grasp_margin: 0.5            # the hands close at most this far off the object's mid-height (Figure 4-16b), the whole hand inside H (as the simulation's hands.press_shift)
  min_press_thickness: 1      # two palms pressing a thinner member touch it at few points (training labels)
  max_hand_lever: 3           # a rigid ring held at its rim by one hand twists beyond this mean radius (training labels)
  grasp_ratio: 0.84            # palm area / grasped area above this: one hand (section 4.10.2)
  min_slide_area: 1            # in^2 of flat contact for rule 6 (sliding) to apply
  hot_limit: 60                # degrees Celsius, rule 17
  cold_limit: -10              # degrees Celsius, rule 18

ranking:                       # engine/ranking.py (sections 4.10.3-4.10.4)
  unfit_after_failures: 1      # poor-strategy failures recorded in a scene that make a strategy unfit there
  equivalent_sample_size: 5    # BDeu prior strength of the eight networks
  tie_seed: 0                  # seed of the random choice between strategies still tied

intake:                        # engine/intake.py: an object descriptor from a mesh (manip intake)
  attachment_tolerance: 0.1    # in (2.5 mm): a shell whose open end (or a cluster of vertices) comes this close to the body meets it there; a mug's handle ends 0.07-0.08 in off its cup (pybullet_data)
  rod_max_thickness: 2.0       # in: a closed shell no thicker than this across (both small sides of its oriented box) is one a hand closes round in a power grasp (ergonomic handle diameters run 1.2-2 in) ...
  rod_min_aspect: 4.0          # ... and, at least this many times as long as it is thick ...
  rod_min_length: 3.0          # ... and at least this long (in: about a palm's width, what a power grasp closes along), a rod: a separate part, not merged into the body (a brick's 1.1 in inner ribs are not)
  rod_slice_step: 0.25         # in: a body's cross-sections are measured this far apart along each axis of its oriented box, to find a rod moulded into one end of it
