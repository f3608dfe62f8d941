# Experiment box with handles (section 2.3, Figure 2-6b): 14 in x 9 in x 10 in cardboard box
# with two foam-ring handles, a hybrid of the box and the ring on rope (Figure 2-7b).
# Ring size (4.5 in outer diameter, 1 in foam: a 2.5 in hole that loops over Xylo's rod) and
# placement (centred on the two 9 x 10 end faces, ring plane vertical) are our choice.
kind: object
name: box_with_handles
label: box with handles
set: experiment
catalogue_order: 3
hybrid_of: [box, ring_on_rope]
parts:
  - name: body
    shape: box
    size: [14, 9, 10]
    material: cardboard
  - name: handle_left
    shape: torus
    major_radius: 1.75
    minor_radius: 0.5
    axis: [0, 1, 0]
    center: [-8.75, 0, 0]
    material: foam
    role: handle
  - name: handle_right
    shape: torus
    major_radius: 1.75
    minor_radius: 0.5
    axis: [0, 1, 0]
    center: [8.75, 0, 0]
    material: foam
    role: handle
conventions:
  orientation: {upside_down: flat}
properties:
  is_rigid: true
  is_solid: true
  has_handles: true
