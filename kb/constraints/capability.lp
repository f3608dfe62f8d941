% Capability criteria (sections 4.9 and 4.10.2): what the manipulator's hands can hold and
% what the receivers can take. Each criterion is labelled; the strategy layer applies them.

%@ criterion(grasp_capacity): One hand suffices when the palm area P is more than 0.84 of the grasped surface's area; otherwise two hands are needed (section 4.9.2; cut-off from the calibration balls of section 4.10.2).
% The grasped surface of a compact part is its whole surface (the calibration balls). A thin
% member (a ring's tube, a rope) held locally carries the rest of the object: on a flexible
% object the rest hangs from it within the flexible member's limits (rule 5), so the surface
% is the half of its girth under the palm over the palm's width (Table 4.3 a, c: one hand holds
% the ring on rope by its ring or rope); on a rigid object the hand must carry the whole object,
% and it is the object's whole surface (section 4.9.2, "the surface area of each object";
% Scenarios A-C take the box with handles with two hands). Areas in thousandths of in^2;
% P * 1000 / area > ratio (in thousandths).
% A rod (a part a hand closes round, several times as long as thick: manip intake's role, or a
% descriptor's) is a thin member as a ring's tube is: the hand wraps it, and held by it alone
% the hand carries what the rod is joined to.
thin_member(O, P) :- geom_ring(O, P, _, _, _).
thin_member(O, P) :- desc_part_flexible(O, P).
thin_member(O, P) :- desc_part_role(O, P, rod).
member_thickness(O, P, T) :- geom_ring(O, P, _, _, T).
member_thickness(O, P, T) :- desc_part_flexible(O, P), geom_part_thickness(O, P, T), not geom_ring(O, P, _, _, _).
grasp_area(A, O, P, Area) :- manipulator(A), geom_part_area(O, P, Area), not thin_member(O, P).
grasp_area(A, O, P, 3142 * T / 2000 * W / 1000) :- manipulator(A), member_thickness(O, P, T), flexible(O), desc_palm_width(A, W).
grasp_area(A, O, P, Area) :- manipulator(A), thin_member(O, P), rigid(O), geom_surface_area(O, Area).
hands_needed(A, O, P, 1) :- desc_palm_area(A, Palm), grasp_area(A, O, P, Area), Area > 0,
    param(grasp_ratio, R), Palm * 1000 / Area > R.
hands_needed(A, O, P, 2) :- desc_palm_area(A, _), grasp_area(A, O, P, _), not hands_needed(A, O, P, 1).

%@ criterion(xylo_arm_gap): Xylo's arms are held a fixed distance apart; an object laid across them must be longer than the gap plus a margin, else it falls between them (section 4.9.3, Figure 4-18a).
falls_between_arms(O, Or, R) :- object(O), orientation(Or), desc_receiving(R, arm_gap, G), param(xylo_lay_margin, M),
    geom_body_largest_horizontal_dimension(O, Or, L), L < G + M.

%@ criterion(human_unbounded_range): Humans have an unbounded range of motion for receiving objects (section 4.9.3).
receives_anywhere(R) :- desc_receiving(R, unbounded_range, true).

% --- reach (section 4.9.1, Figure 4-16) ------------------------------------------------------
% Where an object is: resting on a surface support its bottom is the support's top; hung, its
% centre is at the support's hold height. Heights in thousandths of an inch.
object_span(O, Or, S, Z, Z + D) :- config(O, Or, S), surface(S), geom_support_top(S, Z, _),
    geom_vertical_dimension(O, Or, D).
object_span(O, Or, S, C - D / 2, C + D / 2) :- config(O, Or, S), hanging(S), desc_hold_height(S, C),
    geom_vertical_dimension(O, Or, D).
safe_range(A, Start, Start + Range) :- manipulator(A), desc_reach(A, Range, Start).
inside_range(A, O, Or, S, In, D) :- safe_range(A, Low, High), object_span(O, Or, S, B, T), D = T - B,
    Lo = #max { B; Low }, Hi = #min { T; High }, In = #max { Hi - Lo; 0 }.

%@ criterion(reach): The robot grasps only objects within its safe vertical range H, with at least 31 % of the object's vertical dimension D inside H (section 4.9.1).
reach_share_ok(A, O, Or, S) :- inside_range(A, O, Or, S, In, D), param(reach_fraction, F), In * 1000 >= F * D.

%@ criterion(grasp_height): Nexi's hands close around an object at its mid-height (Figure 4-16b), within grasp_margin of it, and H confines the whole hand (section 4.9.1; Figure 4-15's arc "extends to the ends of her end effectors"): a hand as tall as the palm is wide must fit inside H there; so the 6 in cylinder lying on the floor, centred at H's lower limit, is out of reach however close the robot drives (Figure 4-16a; docs/decisions.md).
% A hand of palm width W centred at C spans C - W/2 to C + W/2; some C within M of the mid-height
% fits inside H when the mid-height lies between Low + W/2 - M and High - W/2 + M.
hand_height(A, W) :- manipulator(A), desc_palm_width(A, W).
hand_height(A, 0) :- manipulator(A), not desc_palm_width(A, _).
mid_height(O, Or, S, (B + T) / 2) :- object_span(O, Or, S, B, T).
grasp_height_ok(A, O, Or, S) :- safe_range(A, Low, High), mid_height(O, Or, S, Mid), param(grasp_margin, M),
    hand_height(A, W), Mid >= Low + W / 2 - M, Mid <= High - W / 2 + M.

reachable(A, O, Or, S) :- reach_share_ok(A, O, Or, S), grasp_height_ok(A, O, Or, S).
out_of_reach(A, O, Or, S, criterion(reach), (inside_h(In), vertical_dimension(D))) :-
    inside_range(A, O, Or, S, In, D), not reach_share_ok(A, O, Or, S).
out_of_reach(A, O, Or, S, criterion(grasp_height), (grasp_height(Mid), range_low(Low), range_high(High))) :-
    safe_range(A, Low, High), mid_height(O, Or, S, Mid), not grasp_height_ok(A, O, Or, S).

% --- the receptacle (section 4.9.3, Figure 4-19) ----------------------------------------------
%@ criterion(receptacle_clearance): The grasp and retraction must carry the object over the receptacle's height while the hands stay inside H (section 4.9.3, Figure 4-19: grasping the upright floor cylinder at its top would lift the hands out of H).
% GraspAt is where the hands hold the object: at its middle, at its top, or from under its bottom.
grasp_offset(O, Or, middle, D / 2) :- geom_vertical_dimension(O, Or, D).
grasp_offset(O, Or, top, D) :- geom_vertical_dimension(O, Or, D).
grasp_offset(O, Or, bottom, 0) :- geom_vertical_dimension(O, Or, _).
clears_receptacle(A, O, Or, R, At) :- safe_range(A, _, High), receptacle(R), desc_height(R, Rim),
    grasp_offset(O, Or, At, G), Rim + G <= High.
