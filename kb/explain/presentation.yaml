# How explanations present the knowledge base to a person (manip explain; docs/strategies.md).
# Nothing here changes what is derived: only how a derivation is shown.
kind: presentation

# Atoms that only restate the scene or the vocabulary. A derivation shows none of them: each
# group is folded into one line (its `says`, {scene} standing for the scene in words) and
# the number of atoms it stood for. A predicate is name/arity; a whole subtree below a
# folded atom is folded with it.
scaffolding:
  - name: scene
    says: "the scene: {scene}"
    predicates: [scope/2, scoped/1, in_scope/2, config/3, planning_scene/5, sc/5, plan_manipulator/1,
                 default_manipulator/1, object/1, agent/1, support/1, orientation/1, manipulator/1,
                 receiver/1, human/1, receptacle/1, desc_object/1, desc_agent/1, desc_support/1,
                 desc_role/2, desc_agent_type/2, geom_orientation/2, step/1, hands/1,
                 object_approach/1, receiver_approach/1, reach_extension/1, delivery_extension/1]
  - name: repertoire
    says: "the candidate is one the manipulator's repertoire (kb/repertoire/filter.lp) offers at its step"
    predicates: [candidate/2, valid/2, grasp_maneuver/4, release_maneuver/2, obs_maneuver/1, obs_kind/2,
                 obs_hands/2, obs_grasp_style/2, obs_direction/2, obs_requires/2, obs_order/2]

# Labels in a few words, as the thesis words them (Table 3.3) or as their rule says: what the
# summary of `manip explain` prints after the label, one line per rejected value. The rule's
# whole wording is its `%@` annotation (--full, --json). A label without a title here is
# shown alone.
titles:
  constraint(1): may translate the object in any direction
  constraint(2): may not rotate the object about an axis on its body
  constraint(3): may not touch the supports to aid manipulation
  constraint(4): no configuration that is dynamically unstable
  constraint(5): a handle left free for a human receiver
  criterion(xylo_lay_across): L at least Xylo's arm gap plus a margin
  criterion(xylo_arm_gap): shorter than the arm gap plus a margin, it falls between the arms
  criterion(xylo_ring): a ring feature loops over an end effector
  criterion(grasp_capacity): one hand only when the palm covers more than 0.84 of the grasped area
  criterion(push_needs_a_surface): push and collect needs a surface support
  criterion(retract_direction): retract up off a surface, down off a hanging support
  criterion(receiver_approach): the receiver is approached as it says
  criterion(approach_blocked): nowhere to stand on that side, or something in the way
  criterion(approach_equivalence): any direction, where every side looks the same
  criterion(extension_direction): extend forward to a surface, also upward to a hung object
  criterion(reach): at least 31 % of the object's height inside H
  criterion(grasp_height): the whole hand inside H at the object's mid-height
  criterion(lift_room): the hands must rise inside H to lift it
  criterion(press_height): faces tall enough to press
  criterion(press_opposite_contacts): the hands meet opposite contacts within the friction cone
  criterion(same_hands): the same hands throughout
  criterion(grasp_follows_approach): press the faces the approach presents
  criterion(hang_needs_a_free_ring): hanging needs a ring the hands leave free
  criterion(receptacle_clearance): carried over the receptacle's rim inside H
  criterion(scoop_reach): the object's bottom, where the palms go in, inside H
  criterion(scoop_needs_an_undercut): flat palms get in only under a bottom that curves up from the support
  criterion(scoop_from_a_surface): a scoop lifts only what rests on a surface
  criterion(toss_from_open_palms): a toss throws only what lies on open palms
  criterion(hang_ring_as_found): hang by a ring over the centre of mass as found
  criterion(regrasp_presents_a_handle): a regrasp presents a handle to a receiver who needs one
  criterion(regrasp_wraps_the_handles): the hands close round handles clear of the support
  criterion(regrasp_carry): one hand carries the object hung from a thin top handle
  criterion(regrasp_room): both hands inside H as the object turns
  criterion(regrasp_follows_approach): take the handles the approach presents
  criterion(regrasp_one_hand): one hand delivers after the regrasp
  future_work(tactile_regrasp): tactile hands may regrasp (section 7.2.2)
  social(front_approach): robots approach humans from the front
  social(japan_gift_two_hands): a gift is handed over with both hands

# Measures: facts reach clingo as integers in thousandths of these units (docs/kb-authoring.md);
# a person sees them divided back, with the unit. A unit is written in, in², in³, °, °C, lb,
# or 1 (a ratio, no unit shown); products and quotients of them are worked out
# (engine/quantities.py), so 16.92 in² * 1000 / 712 in² is a ratio of 0.024.
units:
  # Detail terms of rejections (the triggering values) and parameters, by name.
  terms:
    in: [height, bottom, range_top, range_high, range_low, grasp_height, vertical_dimension, inside_h, hands_top,
         largest_horizontal_dimension, body_largest_horizontal_dimension, largest_dimension, needs, thickness,
         rim_height, opening, arm_gap, rod_diameter, cavity_opening, cavity_depth, large_object_dimension,
         xylo_lay_margin, finger_thickness, min_press_height, retract_lift, grasp_margin, min_press_thickness,
         max_hand_lever, stability_tolerance, roll_tolerance, diameter, inner_diameter, width, length, span]
    in²: [palm_area, grasped_area, area, contact_area, narrow_top_area, min_slide_area]
    in³: [volume, cavity_volume]
    "°": [topple_degrees, tipping_angle, angle]
    "°C": [temperature, hot_limit, cold_limit]
    "1": [grasp_ratio, reach_fraction, press_friction, thin_ratio, thickness_ratio, ratio]
  # Input facts (engine/facts.py): the unit of each argument, in order (~: not a measure; key:
  # the unit `terms` gives the name in the argument before it), and where the fact comes from:
  # `field` is the field of the descriptor named by the first argument (or of `file`, a file of
  # the knowledge base), `computed` what the geometry layer computed it from ({N}: the N-th argument).
  facts:
    desc_height/2: {units: [~, in], field: height}
    desc_shoulder_height/2: {units: [~, in], field: shoulder_height}
    desc_arm_length/2: {units: [~, in], field: arm_length}
    desc_arms/2: {field: arms}
    desc_end_effector/3: {field: end_effectors}
    desc_palm_area/2: {units: [~, in²], field: end_effectors.palm_area}
    desc_palm_width/2: {units: [~, in], field: end_effectors.palm_width}
    desc_palm_opens_flat/1: {field: end_effectors.palm_opens_flat}
    desc_tactile/2: {field: "tactile_sensors.{2}"}
    desc_reach/3: {units: [~, in, in], field: reach}
    desc_receiving/3: {units: [~, ~, key], field: "receiving.{2}"}
    desc_receiving/4: {units: [~, ~, ~, key], field: "receiving.{2}"}
    desc_hold_height/2: {units: [~, in], field: hold_height}
    desc_support_type/2: {field: type}
    desc_support_size_class/2: {field: size_class}
    desc_part/2: {field: "parts ({2})"}
    desc_part_shape/3: {field: "parts ({2}).shape"}
    desc_part_role/3: {field: "parts ({2}).role"}
    desc_part_material/3: {field: "parts ({2}).material"}
    desc_part_flexible/2: {field: "parts ({2}).flexible"}
    desc_same_orientation/3: {field: "conventions.orientation.{2}"}
    desc_same_approach/3: {field: "conventions.approach.{2}"}
    desc_property/3: {units: [~, ~, key], field: "properties.{2}"}
    desc_mobile/1: {field: mobile}
    desc_has_face/1: {field: has_face}
    desc_has_eyes/1: {field: has_eyes}
    desc_can_bend_forward/1: {field: can_bend_forward}
    param/2: {units: [~, key], field: "reasoning.{1}", file: parameters.yaml}
    geom_volume/2: {units: [~, in³], computed: "the meshes of {1}"}
    geom_surface_area/2: {units: [~, in²], computed: "the meshes of {1}"}
    geom_bounding_volume/2: {units: [~, in³], computed: "the meshes of {1}"}
    geom_largest_dimension/2: {units: [~, in], computed: "the meshes of {1}"}
    geom_thickness_ratio/2: {units: [~, "1"], computed: "the meshes of {1}"}
    geom_single_shape/2: {computed: "the parts of {1}"}
    geom_mirror_parts/3: {computed: "the meshes of parts {2} and {3}"}
    geom_part_volume/3: {units: [~, ~, in³], computed: "the mesh of part {2}"}
    geom_part_area/3: {units: [~, ~, in²], computed: "the mesh of part {2}"}
    geom_part_genus/3: {computed: "the mesh of part {2}"}
    geom_part_thickness/3: {units: [~, ~, in], computed: "the mesh of part {2}"}
    geom_part_extent/5: {units: [~, ~, in, in, in], computed: "the mesh of part {2}"}
    geom_ring/5: {units: [~, ~, in, in, in], computed: "the mesh of part {2}"}
    geom_round/2: {computed: "the mesh of part {2}"}
    geom_flat_face/4: {units: [~, ~, ~, in²], computed: "the mesh of part {2}"}
    geom_dimensions/5: {units: [~, ~, in, in, in], computed: "the meshes of {1}, turned {2}"}
    geom_vertical_dimension/3: {units: [~, ~, in], computed: "the meshes of {1}, turned {2}"}
    geom_largest_horizontal_dimension/3: {units: [~, ~, in], computed: "the meshes of {1}, turned {2}"}
    geom_body_largest_horizontal_dimension/3: {units: [~, ~, in], computed: "the meshes of {1}'s body, turned {2}"}
    geom_footprint_symmetric/2: {computed: "the meshes of {1}, turned {2}"}
    geom_flexible_member_vertical/2: {computed: "the meshes of {1}, turned {2}"}
    geom_rests_on_flat_face/2: {computed: "the meshes of {1}, turned {2}"}
    geom_press_offset/4: {units: [~, ~, ~, in], computed: "the meshes of {1}, turned {2}"}
    geom_part_side/4: {computed: "the mesh of part {3}, turned {2}"}
    geom_part_at_top/3: {computed: "the mesh of part {3}, turned {2}"}
    geom_part_at_bottom/3: {computed: "the mesh of part {3}, turned {2}"}
    geom_part_above_center_of_mass/3: {computed: "the mesh of part {3}, turned {2}"}
    geom_stability_margin/4: {units: [~, ~, ~, in], computed: "the meshes of {1}, turned {2}, resting on {3}"}
    geom_tipping_angle/4: {units: [~, ~, ~, "°"], computed: "the meshes of {1}, turned {2}, resting on {3}"}
    geom_contact_area/4: {units: [~, ~, ~, in²], computed: "the meshes of {1}, turned {2}, resting on {3}"}
    geom_rest_height/4: {units: [~, ~, ~, in], computed: "the meshes of {1}, turned {2}, resting on {3}"}
    geom_rolls/3: {computed: "the meshes of {1}, turned {2}, resting on {3}"}
    geom_support_top/3: {units: [~, in, in²], computed: "the mesh of {1}'s top"}
    approach_blocked/4: {computed: "the room's layout: where {2} and the receivers stand, and the boxes in the way (kb/descriptors/room/, --obstacle)"}
