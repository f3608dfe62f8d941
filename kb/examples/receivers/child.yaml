# A child, smaller than the adult and with hands lower (kb/descriptors/agents/human.yaml), an
# example receiver added by data alone (docs/kb-authoring.md, "A new receiver"). Sizes are ours:
# about a seven-year-old's (48 in tall, hands about 3 in wide).
kind: agent
name: child
label: child
agent_type: human
physical: true
roles: [receiver]
height: 48
arms: 2
mobile: true
can_manipulate: true
can_bend_forward: true
has_face: true
has_eyes: true
end_effectors:
  type: human_hand
  count: 2
  palm_opens_flat: true
  palm_width: 3
tactile_sensors:
  end_effectors: true
  head: true
  whole_body: true
  whole_arm: true
receiving:
  unbounded_range: true
  approach: front
