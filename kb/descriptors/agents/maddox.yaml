# Maddox, the second-generation MDS robot of the thesis's future work (section 7.3,
# Figure 7-1b): hands that open flat. Sizes the thesis does not give are Nexi's.
kind: agent
name: maddox
label: Maddox
agent_type: robot
physical: true
roles: [manipulator, receiver]   # a receiver only when asked (section 7.3.2): not in the catalogue
height: 47
arms: 2
mobile: true
can_manipulate: true
can_bend_forward: false
has_face: true
has_eyes: true
end_effectors:
  type: five_finger_hand
  count: 2
  palm_area: 16.92
  palm_width: 4.1             # the side of a square of area P (our estimate)
  palm_opens_flat: true
tactile_sensors:
  end_effectors: false
  head: false
  whole_body: false
  whole_arm: false
reach:
  safe_vertical_range: 40.8
  range_start_height: 3
receiving:
  own_grasp: true            # takes an object with its own hands and grasp repertoire (section 7.3.2)
  approach: front            # approached from the front, face to face, as its hands reach forward
