# Training ring on rope (section 2.3, Figure 2-5e): a 12 in outer-diameter foam ring on a
# flexible rope. Its vertical dimension lying flat is 2 in (section 4.10.2), so the foam tube
# is 2 in thick. The rope length (18 in) and thickness (0.5 in) are our choice.
kind: object
name: ring_on_rope
label: ring on rope
set: training
catalogue_order: 2
catalogue_approach_order:   # Appendix A lists the ring lying flat from the side first (scenes 10-15), hung upright from the front first (16, 17)
  flat: [side, front]
parts:
  - name: ring
    shape: torus
    major_radius: 5
    minor_radius: 1
    axis: [0, 0, 1]           # ring lying flat
    material: foam
    role: ring
  - name: rope
    shape: rope
    radius: 0.25
    length: 18
    axis: [1, 0, 0]
    center: [14.5, 0, 0]      # tied to the ring's outer edge
    material: rope
    flexible: true
orientations:
  upright: [0, -90, 0]        # hung by the rope: rope vertical above the ring
conventions:
  orientation: {upside_down: flat}
properties:
  is_rigid: false
  is_solid: true
