# Training cylinder (section 2.3, Figure 2-5c): 6 in diameter x 4 ft foam.
kind: object
name: cylinder
label: cylinder
set: training
catalogue_order: 1
parts:
  - name: body
    shape: cylinder
    radius: 3
    length: 48
    axis: [1, 0, 0]           # lying along x in the flat orientation
    material: foam
conventions:
  orientation: {upside_down: flat}   # as printed in Appendix B
properties:
  is_rigid: true
  is_solid: true
