# Training flat plate (section 2.3, Figure 2-5b): 1.5 ft x 2.5 ft cardboard.
# The thesis gives no thickness; 0.25 in (one sheet of corrugated board) is our choice (docs/decisions.md).
kind: object
name: flat_plate
label: flat plate
set: training
catalogue_order: 3
parts:
  - name: plate
    shape: box
    size: [30, 18, 0.25]
    material: cardboard
conventions:
  orientation: {upside_down: flat}
properties:
  is_rigid: true
  is_solid: true
  has_flat_surface: true
