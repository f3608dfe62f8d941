# The receptacle, a "Toys for Tots" bin (section 4.9.3, Figure 5-1b): static; only its height
# matters to the thesis. Its size is our choice.
kind: agent
name: bin
label: receptacle
agent_type: receptacle
physical: true
roles: [receiver]
height: 18
arms: 0
mobile: false
can_manipulate: false
has_face: false
has_eyes: false
receiving:
  cavity_opening: [24, 18]
  cavity_depth: 17
  approach: any              # a static box: any side will do (Table 4.1)
