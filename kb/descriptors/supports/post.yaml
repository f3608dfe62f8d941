# The post (Figure 2-8c): a pedestal with a narrow top. The thesis gives no size: a 2 in
# diameter top at 36 in is our choice (docs/decisions.md).
kind: support
name: post
label: post
catalogue_order: 5
type: surface
parts:
  - name: pole
    shape: cylinder
    radius: 1
    length: 36
    axis: [0, 0, 1]
    center: [0, 0, 18]
