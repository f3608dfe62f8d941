% Capability criteria (sections 4.9 and 4.10.2): what the manipulator's hands can hold and
% what the receivers can take. Each criterion is labelled; the strategy layer applies them.

%@ criterion(grasp_capacity): One hand suffices when the palm area P is more than 0.84 of the grasped surface's area; otherwise two hands are needed (section 4.9.2; cut-off from the calibration balls of section 4.10.2).
% Palm and areas are in thousandths of in^2, the ratio in thousandths: P * 1000 / area > ratio.
hands_needed(A, O, P, 1) :- manipulator(A), desc_palm_area(A, Palm), geom_part_area(O, P, Area), Area > 0,
    param(grasp_ratio, R), Palm * 1000 / Area > R.
hands_needed(A, O, P, 2) :- manipulator(A), desc_palm_area(A, _), geom_part_area(O, P, _),
    not hands_needed(A, O, P, 1).

%@ criterion(xylo_arm_gap): Xylo's arms are held a fixed distance apart; an object laid across them must be longer than the gap plus a margin, else it falls between them (section 4.9.3, Figure 4-18a).
falls_between_arms(O, Or, R) :- object(O), orientation(Or), desc_receiving(R, arm_gap, G), param(xylo_lay_margin, M),
    geom_body_largest_horizontal_dimension(O, Or, L), L < G + M.

%@ criterion(human_unbounded_range): Humans have an unbounded range of motion for receiving objects (section 4.9.3).
receives_anywhere(R) :- desc_receiving(R, unbounded_range, true).
