# Experiment half cylinder (section 2.3, Figure 2-6c): a 6 in diameter x 18 in foam cylinder
# cut lengthwise, a hybrid of the flat plate and the cylinder (Figure 2-7a).
# Flat: lying on its flat face; upside-down: on its round side; upright: on a half-disc end.
kind: object
name: half_cylinder
label: half cylinder
set: experiment
catalogue_order: 1
hybrid_of: [flat_plate, cylinder]
parts:
  - name: body
    shape: half_cylinder
    radius: 3
    length: 18
    axis: [1, 0, 0]
    flat_normal: [0, 0, -1]   # flat face down
    material: foam
conventions:
  orientation: {}             # all three orientations distinct (Appendix B)
properties:
  is_rigid: true
  is_solid: true
  has_flat_surface: true
