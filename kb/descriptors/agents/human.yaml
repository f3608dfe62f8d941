# A human: receiver in the experiments, manipulator in the pilot study (sections 4.3, 4.9.3).
kind: agent
name: human
label: human
agent_type: human
physical: true
roles: [manipulator, receiver]
height: 68
arms: 2
mobile: true
can_manipulate: true
can_manipulate_magnets: true
can_bend_forward: true
has_face: true
has_eyes: true
end_effectors:
  type: human_hand
  count: 2
  palm_opens_flat: true
  palm_width: 4
tactile_sensors:
  end_effectors: true
  head: true
  whole_body: true
  whole_arm: true
receiving:
  unbounded_range: true      # section 4.9.3
  approach: front            # social: humans are approached from the front (section 4.6.2)
