# Experiment inflatable ball (section 2.3, Figure 2-6d): 36 in diameter. The caption of
# Figure 2-7c says "6 times the volume" of the foam ball; 36 in is 6 times its diameter
# (216 times its volume). We keep the printed 36 in diameter (docs/decisions.md).
kind: object
name: inflatable_ball
label: inflatable ball
set: experiment
catalogue_order: 4
hybrid_of: [foam_ball]
parts:
  - name: ball
    shape: sphere
    radius: 18
    material: vinyl
conventions:
  orientation: {upright: flat, upside_down: flat}
  approach: {side: front}
properties:
  is_rigid: true
  is_solid: false
  has_cavity: true
