# Training foam ball (section 2.3, Figure 2-5d): 6 in diameter.
kind: object
name: foam_ball
label: foam ball
set: training
catalogue_order: 5
parts:
  - name: ball
    shape: sphere
    radius: 3
    material: foam
conventions:
  orientation: {upright: flat, upside_down: flat}
  approach: {side: front}
properties:
  is_rigid: true
  is_solid: true
