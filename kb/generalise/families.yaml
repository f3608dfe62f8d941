# The generalisation benchmark's objects (issue 14, item 3; engine/generalise.py): seeded
# procedural families, each part's numbers drawn uniformly from [low, high] (a number is fixed),
# and meshes nobody here wrote, taken in through `manip intake`. Sizes are inches. A part's
# `at` places it against the body: `end_x` centres a handle on the body's +x end, sunk by 0.3 of
# its tube; `-end_x` the -x end; `end_of_ring` hangs a rope from the ring's outer edge.
kind: generalise
seed: 0
targets:                   # the issue's targets (issue 14, item 3): the least agreement the benchmark asks for
  rank1: 0.90              # the rank-1 strategy delivers in physics
  rejections: 0.80         # a rejected candidate does not deliver
  scenes: 0.85             # "impossible" <=> no executed candidate of the scene delivers
families:
  - name: box              # boxes across the L = 23 in line of Xylo's arms
    count: 30
    parts:
      - {name: body, shape: box, size: [[3, 30], [2.5, 20], [1.5, 14]], material: cardboard}
  - name: rod
    count: 15
    parts:
      - {name: body, shape: cylinder, radius: [0.25, 1.5], length: [6, 40], axis: [1, 0, 0], material: cardboard}
  - name: plate
    count: 15
    parts:
      - {name: body, shape: box, size: [[6, 24], [5, 20], [0.25, 0.75]], material: cardboard}
  - name: ball             # on both sides of the one-hand capacity cut-off
    count: 20
    parts:
      - {name: body, shape: sphere, radius: [0.6, 8], material: foam}
  - name: ring
    count: 15
    parts:
      - {name: ring, shape: torus, major_radius: [1.5, 8], minor_radius: [0.3, 1.2], axis: [0, 0, 1], material: foam, role: ring}
  - name: ring_on_rope
    count: 10
    parts:
      - {name: ring, shape: torus, major_radius: [1.5, 6], minor_radius: [0.4, 1], axis: [0, 0, 1], material: foam, role: ring}
      - {name: rope, shape: rope, radius: 0.25, length: [8, 24], axis: [1, 0, 0], material: rope, flexible: true, at: end_of_ring}
  - name: box_with_one_handle
    count: 10
    parts:
      - {name: body, shape: box, size: [[6, 20], [4, 14], [4, 12]], material: cardboard}
      - {name: handle, shape: torus, major_radius: [1.25, 2.5], minor_radius: [0.3, 0.6], axis: [0, 1, 0], material: foam, role: handle, at: end_x}
  - name: box_with_two_handles
    count: 10
    parts:
      - {name: body, shape: box, size: [[6, 20], [4, 14], [4, 12]], material: cardboard}
      - {name: handle_left, shape: torus, major_radius: [1.25, 2.5], minor_radius: [0.3, 0.6], axis: [0, 1, 0], material: foam, role: handle, at: -end_x}
      - {name: handle_right, same_as: handle_left, at: end_x}
meshes:                    # paths inside pybullet_data (shipped with pybullet)
  - {path: objects/mug.urdf, material: cardboard}
  - {path: torus/torus_textured.obj, units: in, scale: 4, material: foam}
  - {path: jenga/jenga.urdf, material: cardboard}
  - {path: lego/lego.urdf, material: cardboard}
  - {path: teddy_vhacd.urdf, material: foam}
  - {path: duck_vhacd.urdf, material: foam}
  - {path: random_urdfs, material: cardboard, count: 100}   # the first 100 of random_urdfs/NNN/NNN.urdf
