# The floor (Figure 2-8e): the 15 ft x 12 ft room of section 2.5.
kind: support
name: floor
label: floor
catalogue_order: 1
type: surface
parts:
  - name: floor
    shape: box
    size: [180, 144, 2]
    center: [0, 0, -1]        # top face at height 0
