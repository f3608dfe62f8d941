# A wall shelf: an open box whose floor is 30 in up (a cavity at a height), an example receiver
# added by data alone (docs/kb-authoring.md, "A new receiver"). Sizes are ours.
kind: agent
name: shelf
label: shelf
agent_type: receptacle
physical: true
roles: [receiver]
height: 38                   # its rim; the cavity's floor is 38 - 8 = 30 in up
arms: 0
mobile: false
can_manipulate: false
has_face: false
has_eyes: false
receiving:
  cavity_opening: [20, 14]   # across its front, along it
  cavity_depth: 8
  approach: any
