# A second Xylo-like robot whose arms are held 16 in apart (Xylo's: 22 in), an example receiver
# added by data alone (docs/kb-authoring.md, "A new receiver"). Sizes are ours.
kind: agent
name: xylo_narrow
label: the narrow Xylo
agent_type: robot
physical: true
roles: [receiver]
height: 22
arms: 2
mobile: false
can_manipulate: false
has_face: false
has_eyes: false
end_effectors:
  type: ball_and_stick
  count: 2
receiving:
  arm_gap: 16
  rod_diameter: 1.5
  approach: front
