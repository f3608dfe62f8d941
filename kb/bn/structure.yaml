# The structure of the eight Bayesian networks (section 4.5, Figure 4-8): one per step of a
# strategy. Each network has the step's `value` (a maneuver or direction, worded as in the
# thesis), its `success` (S = 0, 1 or 2 of section 4.10.1) and scene factors derived in
# kb/bn/factors.lp. Edges are knowledge: what influences what. The grasp's `value` is its
# maneuver and `target` the kind of feature the hands hold (kb/bn/factors.lp), so what is
# learned on one object carries over to others with the same features (section 4.1). The
# networks of the approach (1), the grasp (3) and the release (7) condition on `round` rather
# than `shape`: the experiment objects' shapes
# (half cylinder, box with handles, balls on rope) are none of the training ones, while their
# roundness and the kinds of feature held are, so a full table over `shape` would leave every
# experiment grasp, approach and release with the uninformed prior; for the same reason the
# approach and the reach to the object (1, 2) condition on the `posture` the geometry gives
# (standing or lying), not on the orientation's name; and the release (7) not on `flexible`,
# since the only training object with a ring to hang on Xylo is the flexible ring on rope
# (docs/decisions.md). The reach to the receiver (6) conditions on `flexible`, as the retraction
# (4) does: a ring whose rope hangs from the hands is threaded onto a rod swinging and dragging,
# a rigid object is not, so one's trials say little of the other's (docs/decisions.md, "The
# reach to the receiver learns apart for flexible objects").
kind: networks
networks:
  - {step: 1, name: approach_object, edges: [[value, success], [round, success], [posture, success]]}
  - {step: 2, name: extend_to_object, edges: [[value, success], [support, success], [posture, success]]}
  - {step: 3, name: grasp, edges: [[value, success], [target, success], [round, success], [support, success]]}
  - {step: 4, name: retract_with_object, edges: [[value, success], [support, success], [flexible, success]]}
  - {step: 5, name: approach_receiver, edges: [[value, success], [receiver, success]]}
  - {step: 6, name: extend_to_receiver, edges: [[value, success], [receiver, success], [flexible, success]]}
  - {step: 7, name: release, edges: [[value, success], [receiver, success], [round, success]]}
  - {step: 8, name: retract_after_delivery, edges: [[value, success], [receiver, success]]}
