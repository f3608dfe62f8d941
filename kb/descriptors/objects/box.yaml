# Training box (thesis section 2.3, Figure 2-5a): 2 ft x 1.5 ft x 1.5 ft cardboard.
kind: object
name: box
label: box
set: training
catalogue_order: 4
parts:
  - name: body
    shape: box
    size: [24, 18, 18]        # length x width x height, in the flat orientation
    material: cardboard
conventions:                  # Appendix B
  orientation: {upright: flat, upside_down: flat}
  approach: {side: front}
properties:
  is_rigid: true
  is_solid: true
  has_cavity: false
  colour: brown
