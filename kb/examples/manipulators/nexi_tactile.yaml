# Nexi with tactile sensing in her hands: the robot of section 7.2.2's future work ("with enhanced
# tactile sensors, maneuvers like object re-grasping and re-orientation could be considered").
# An example manipulator added by data alone (docs/kb-authoring.md, "A new robot"): Nexi's
# descriptor with its end effectors' tactile sensing on; every other number is Nexi's.
kind: agent
name: nexi_tactile
label: tactile Nexi
agent_type: robot
physical: true
roles: [manipulator]
height: 47
arms: 2
mobile: true
can_manipulate: true
can_manipulate_magnets: false
can_bend_forward: false
has_face: true
has_eyes: true               # stereo cameras, used for face detection only
end_effectors:
  type: four_finger_hand
  count: 2
  palm_area: 16.92           # in^2, palm polygon of Figure 4-17
  palm_width: 4.1             # the side of a square of area P (our estimate)
  palm_opens_flat: false     # fingers fixed in a U shape
tactile_sensors:             # capacitive sensing in the palms and fingers (section 7.2.2)
  end_effectors: true
  head: false
  whole_body: false
  whole_arm: false
reach:
  safe_vertical_range: 40.8  # H = 3.4 ft: the arm arc reduced by 30 %
  range_start_height: 3      # H is measured from 3 in above the ground
