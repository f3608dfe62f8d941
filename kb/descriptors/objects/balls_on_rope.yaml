# Experiment balls on rope (section 2.3, Figure 2-6a): two 3 in foam balls joined by a
# flexible rope. The rope length (12 in) and thickness (0.5 in) are our choice.
kind: object
name: balls_on_rope
label: balls on rope
set: experiment
catalogue_order: 2
hybrid_of: [foam_ball, ring_on_rope]
parts:
  - name: ball_left
    shape: sphere
    radius: 1.5
    center: [-7.5, 0, 0]
    material: foam
  - name: ball_right
    shape: sphere
    radius: 1.5
    center: [7.5, 0, 0]
    material: foam
  - name: rope
    shape: rope
    radius: 0.25
    length: 12
    axis: [1, 0, 0]
    material: rope
    flexible: true
conventions:
  orientation: {upside_down: flat}   # Figure 5-2
properties:
  is_rigid: false
  is_solid: true
