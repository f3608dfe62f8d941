# The table (Figure 2-8d). The thesis gives no size: a 48 in x 30 in top at 29 in (a common
# table) is our choice.
kind: support
name: table
label: table
catalogue_order: 2
type: surface
parts:
  - name: top
    shape: box
    size: [48, 30, 1.5]
    center: [0, 0, 28.25]
  - name: leg_front_left
    shape: cylinder
    radius: 1
    length: 27.5
    axis: [0, 0, 1]
    center: [-22, -13, 13.75]
  - name: leg_front_right
    shape: cylinder
    radius: 1
    length: 27.5
    axis: [0, 0, 1]
    center: [22, -13, 13.75]
  - name: leg_back_left
    shape: cylinder
    radius: 1
    length: 27.5
    axis: [0, 0, 1]
    center: [-22, 13, 13.75]
  - name: leg_back_right
    shape: cylinder
    radius: 1
    length: 27.5
    axis: [0, 0, 1]
    center: [22, 13, 13.75]
