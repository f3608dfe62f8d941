# Nexi, the manipulator (section 2.2.1; Table 3.1 descriptors; sections 4.9.1, 4.9.2).
kind: agent
name: nexi
label: Nexi
agent_type: robot
physical: true
roles: [manipulator, receiver]   # a receiver only when asked (section 7.3.2): not in the catalogue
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
tactile_sensors:             # finger motor current only: no true tactile sensing
  end_effectors: false
  head: false
  whole_body: false
  whole_arm: false
reach:
  safe_vertical_range: 40.8  # H = 3.4 ft: the arm arc reduced by 30 %
  range_start_height: 3      # H is measured from 3 in above the ground
receiving:
  own_grasp: true            # takes an object with its own hands and grasp repertoire (section 7.3.2)
  approach: front            # approached from the front, face to face, as its hands reach forward
