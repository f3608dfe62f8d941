# The human pilot study of section 4.3, transcribed: the maneuvers two human subjects used to
# deliver objects to receivers (Figure 4-4), each with what it needs of the agent who does it.
# The thesis does not print its transcription; this one is authored from Figure 4-4, the
# text of section 4.3, Table 4.2's descriptions and Figure 3-1 (docs/decisions.md).
# robot_maneuver: the name the maneuver takes in a robot's repertoire (its translation to
# the robot's hands); alternative: what an agent uses instead when the maneuver needs a regrasp.
kind: observations
name: pilot_study
label: human pilot study (section 4.3)
source: thesis section 4.3, Figure 4-4, Figure 4-5
maneuvers:
  - name: push_and_collect
    label: push and collect
    kind: grasp
    grasp_style: push
    hands: 2
    robot_maneuver: Push and Collect
    source: Figure 4-4f
    notes: grab one end, push the object across the surface, grab the other end with the other hand
  - name: bimanual_power_grab
    label: bimanual power grab
    kind: grasp
    grasp_style: press
    hands: 2
    robot_maneuver: Bimanual Smash
    source: Figure 4-4d
    notes: U-shaped hands cannot wrap the object; they press it between both palms
  - name: unimanual_power_grab
    label: unimanual power grab
    kind: grasp
    grasp_style: wrap
    hands: 1
    robot_maneuver: Unimanual Power Grab
    source: Figure 4-4g
  - name: bimanual_retract_upward
    label: bimanual retract upward
    kind: retract
    direction: upward
    hands: 2
    robot_maneuver: Upward Bimanual Retract
    source: Table 4.2 (4)
  - name: bimanual_retract_downward
    label: bimanual retract downward
    kind: retract
    direction: downward
    hands: 2
    robot_maneuver: Downward Bimanual Retract
    source: Figure 4-4e
  - name: unimanual_retract_upward
    label: unimanual retract upward
    kind: retract
    direction: upward
    hands: 1
    robot_maneuver: Upward Unimanual Retract
    source: Table 4.2 (6)
  - name: unimanual_retract_downward
    label: unimanual retract downward
    kind: retract
    direction: downward
    hands: 1
    robot_maneuver: Downward Unimanual Retract
    source: Table 4.2 (7)
  - name: open_fingers
    label: open fingers
    kind: release
    hands: 1
    robot_maneuver: Open Fingers
    source: Table 4.2 (8)
  - name: close_fingers
    label: close fingers
    kind: grasp
    grasp_style: closure
    hands: 1
    robot_maneuver: Close Fingers
    source: Table 4.2 (9)
  - name: hang
    label: hang
    kind: release
    hands: 1
    robot_maneuver: Hang
    source: Figure 4-4c
    notes: hang the object onto a support or a receiver
  - name: bimanual_outward_retract
    label: bimanual outward retract
    kind: retract
    direction: outward
    hands: 2
    robot_maneuver: Bimanual Outward Retract
    source: Table 4.2 (11)
    notes: the hands move apart to let the object go
  - name: toss
    label: toss
    kind: release
    hands: 1
    requires: [flat_open_palm]
    robot_maneuver: Toss
    source: Figure 4-4a
    notes: the object leaves an open, flat palm in flight
  - name: scoop
    label: scoop
    kind: grasp
    grasp_style: scoop
    hands: 2
    requires: [flat_open_palm]
    robot_maneuver: Scoop
    source: Figure 4-4b
  - name: overhead_lift
    label: overhead lift
    kind: retract
    direction: upward
    hands: 2
    requires: [reach_above_head]
    robot_maneuver: Overhead Lift
    source: Figure 4-4h
    notes: the object is raised above the head; section 4.3 filters by the arm's range of motion
  - name: whole_arm_carry
    label: whole-arm carry
    kind: carry
    hands: 2
    requires: [whole_arm_manipulation]
    source: section 4.3 text
  - name: whole_body_carry
    label: whole-body carry
    kind: carry
    hands: 2
    requires: [whole_body_manipulation]
    source: section 4.3 text
  - name: reorient_to_present_handle
    label: regrasp to present a handle
    kind: grasp
    grasp_style: turn            # each hand takes a handle; the hands turn the object between them
    hands: 2
    requires: [regrasp]
    alternative: bimanual_power_grab
    source: Figure 3-1
    notes: grasp the sides without handles instead, leaving the handles free (Scenario C)
  - name: hand_to_hand_regrasp
    label: pass the object from hand to hand
    kind: grasp
    grasp_style: wrap
    hands: 2
    requires: [regrasp]
    source: section 4.3 text
  - name: approach_from_front
    label: approach from the front
    kind: navigation
    source: section 4.7
  - name: approach_from_side
    label: approach from the side
    kind: navigation
    source: section 4.7
  - name: approach_from_behind
    label: approach the receiver from behind
    kind: navigation
    requires: [approach_behind_human]
    source: Figure 4-5 lines 7-9
