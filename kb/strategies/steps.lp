% The candidate values of each step for the scene being planned, and every criterion that
% rejects one. Rejections carry their label and the facts that triggered them, so `manip
% explain` can show why; option/2 is what survives. Labels: Table 3.3 constraints, the
% capability criteria (section 4.9), social rules (section 4.6.2) and the few conventions of
% strategy generation, each annotated below or in kb/constraints/.

% Shorthands for the scene.
sc_object(O) :- planning_scene(O, _, _, _, _).
sc(O, Or, S, R, A) :- planning_scene(O, Or, S, R, A).

% --- step 1: approach the object -----------------------------------------------------------
candidate(1, approach(X)) :- sc(_, _, _, _, _), object_approach(X).
same_plan_from_all_sides(O, Or) :- sc(O, Or, _, _, _), desc_same_approach(O, side, front).
same_plan_from_all_sides(O, Or) :- sc(O, Or, _, _, _), geom_footprint_symmetric(O, Or).
direction_does_not_matter(O, Or, S) :- sc(O, Or, S, _, _), same_plan_from_all_sides(O, Or).
direction_does_not_matter(O, Or, S) :- sc(O, Or, S, _, _), hanging(S).

%@ criterion(approach_equivalence): The robot approaches from "any direction" when the approach does not matter: the object looks the same from every side (Appendix B, Table 4.1) or it hangs (section 6.2.4); otherwise it chooses the front or the side (Appendix B).
rejected(1, approach(any), criterion(approach_equivalence), (approach_matters,)) :-
    sc(O, Or, S, _, _), not direction_does_not_matter(O, Or, S).
rejected(1, approach(X), criterion(approach_equivalence), (same_from_every_side,)) :-
    sc(O, Or, S, _, _), same_plan_from_all_sides(O, Or), object_approach(X), X != any.

% --- step 2: extend the hands toward the object --------------------------------------------
candidate(2, extend(D, H)) :- sc(_, _, _, _, _), reach_extension(D), hands(H).
%@ criterion(extension_direction): The hands extend forward to an object on a surface; to a hung object they may also reach upward (Tables 6.2 and 6.4).
rejected(2, extend(upward, H), criterion(extension_direction), (resting_on(S),)) :-
    candidate(2, extend(upward, H)), sc(_, _, S, _, _), surface(S).

% --- step 3: the grasp --------------------------------------------------------------------
% Targets: the two faces the hands meet (lateral), a thin member or a compact part (part(P)),
% the object's top, or one end and then the other (push and collect).
grasp_maneuver(A, M, Style, H) :- plan_manipulator(A), valid(A, M), obs_kind(M, grasp),
    obs_grasp_style(M, Style), obs_hands(M, H), Style != closure.
candidate(3, grasp(M, lateral(X), 2)) :- sc(_, _, _, _, A), grasp_maneuver(A, M, press, 2), object_approach(X).
candidate(3, grasp(M, top, 2))        :- sc(_, _, _, _, A), grasp_maneuver(A, M, press, 2).
candidate(3, grasp(M, part(P), 2))    :- sc(O, _, _, _, A), grasp_maneuver(A, M, press, 2), thin_member(O, P).
candidate(3, grasp(M, part(P), 1))    :- sc(O, _, _, _, A), grasp_maneuver(A, M, wrap, 1), desc_part(O, P).
candidate(3, grasp(M, ends, 2))       :- sc(_, _, _, _, A), grasp_maneuver(A, M, push, 2).

grasp_height(grasp(M, top, H), top) :- candidate(3, grasp(M, top, H)).
grasp_height(grasp(M, T, H), middle) :- candidate(3, grasp(M, T, H)), T != top.

% Reach (kb/constraints/capability.lp): every grasp needs the object within H.
rejected(3, V, Label, Detail) :- candidate(3, V), sc(O, Or, S, _, A), out_of_reach(A, O, Or, S, Label, Detail).

% Grasp capacity: a one-handed grasp needs a part small enough for one palm.
rejected(3, grasp(M, part(P), 1), criterion(grasp_capacity), (palm_area(Palm), grasped_area(Area))) :-
    candidate(3, grasp(M, part(P), 1)), sc(O, _, _, _, A), hands_needed(A, O, P, 2),
    desc_palm_area(A, Palm), grasp_area(A, O, P, Area).

%@ criterion(press_height): Pressing an object between the hands needs faces at least min_press_height tall; a thinner object resting on a surface can only be pressed by touching the surface (Constraint 3).
press_target(lateral(X)) :- object_approach(X).
press_target(top).
rejected(3, grasp(M, T, 2), constraint(3), (criterion(press_height), vertical_dimension(D))) :-
    candidate(3, grasp(M, T, 2)), press_target(T), sc(O, Or, S, _, _), surface(S),
    geom_vertical_dimension(O, Or, D), param(min_press_height, Min), D < Min.

%@ criterion(push_needs_a_surface): Push and collect slides the object across its support (rule 6): it needs a flat face resting on a surface support.
rejected(3, grasp(M, ends, 2), criterion(push_needs_a_surface), (rule(6), support(S))) :-
    candidate(3, grasp(M, ends, 2)), sc(O, Or, S, _, _), not affords(O, slide_when_pushed, Or, S).

% The receptacle: the grasp must let the hands carry the object over its rim inside H.
rejected(3, V, criterion(receptacle_clearance), (grasp_at(At), rim_height(Rim), range_high(High))) :-
    candidate(3, V), grasp_height(V, At), sc(O, Or, _, R, A), receptacle(R), desc_height(R, Rim),
    safe_range(A, _, High), not clears_receptacle(A, O, Or, R, At).

% Which handles a grasp covers: the lateral faces meet the parts on their side of the object.
lateral_axis(front, x). lateral_axis(side, y). lateral_axis(any, x). lateral_axis(any, y).
part_on_axis(O, Or, P, x) :- geom_part_side(O, Or, P, (pos_x; neg_x)).
part_on_axis(O, Or, P, y) :- geom_part_side(O, Or, P, (pos_y; neg_y)).
grasp_handle(O, P) :- sc(O, _, _, _, _), desc_part_role(O, P, (handle; ring)).
covers(grasp(M, lateral(X), H), P) :- candidate(3, grasp(M, lateral(X), H)), sc(O, Or, _, _, _),
    grasp_handle(O, P), lateral_axis(X, Axis), part_on_axis(O, Or, P, Axis).
covers(grasp(M, top, H), P) :- candidate(3, grasp(M, top, H)), sc(O, Or, _, _, _), grasp_handle(O, P), geom_part_at_top(O, Or, P).
covers(grasp(M, part(P), H), P) :- candidate(3, grasp(M, part(P), H)).
handle_left_free(V) :- candidate(3, V), sc(O, _, _, _, _), grasp_handle(O, P), not covers(V, P).
% With a single handle held by one hand, part of it stays free (Table 4.3, strategy c).
handle_left_free(grasp(M, part(P), 1)) :- candidate(3, grasp(M, part(P), 1)), grasp_handle(_, P).

% Constraint 5: a human receiver must find a handle free.
rejected(3, V, constraint(5), (no_handle_left_free,)) :-
    candidate(3, V), sc(O, _, _, R, _), handle_must_stay_free(O, R), not handle_left_free(V).
handle_must_stay_free(O, R) :- sc(O, _, _, R, _), human(R), grasp_handle(O, _).

% --- step 4: retract the hands with the object ----------------------------------------------
candidate(4, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, (upward; downward)).
%@ criterion(retract_direction): The hands retract upward to lift an object off a surface and downward to take it off a hanging support (Tables 4.1 and 6.1-6.4).
rejected(4, retract(M), criterion(retract_direction), (resting_on(S),)) :-
    candidate(4, retract(M)), obs_direction(M, downward), sc(_, _, S, _, _), surface(S).
rejected(4, retract(M), criterion(retract_direction), (hanging_from(S),)) :-
    candidate(4, retract(M)), obs_direction(M, upward), sc(_, _, S, _, _), hanging(S).

% --- step 5: approach the receiver ---------------------------------------------------------
candidate(5, approach(X)) :- sc(_, _, _, _, _), receiver_approach(X).
%@ criterion(receiver_approach): A receiver is approached as its descriptor says: humans and Xylo from the front (social(front_approach); section 6.2.2), a receptacle from any direction (Table 4.1).
rejected(5, approach(any), criterion(receiver_approach), (social(front_approach),)) :- sc(_, _, _, R, _), human(R).
rejected(5, approach(any), criterion(receiver_approach), (approach(front),)) :-
    sc(_, _, _, R, _), not human(R), desc_receiving(R, approach, front).
rejected(5, approach(front), criterion(receiver_approach), (approach(any),)) :-
    sc(_, _, _, R, _), desc_receiving(R, approach, any).

% --- step 6: extend for delivery -----------------------------------------------------------
candidate(6, extend(D, H)) :- sc(_, _, _, _, _), delivery_extension(D), hands(H).

% --- step 7: release to the receiver -------------------------------------------------------
release_maneuver(A, M) :- plan_manipulator(A), valid(A, M), obs_kind(M, release).
candidate(7, release(open_fingers, into_receptacle)) :- sc(_, _, _, R, A), receptacle(R), release_maneuver(A, open_fingers).
candidate(7, release(open_fingers, into_hands))      :- sc(_, _, _, R, A), human(R), release_maneuver(A, open_fingers).
candidate(7, release(open_fingers, onto_arms))       :- sc(_, _, _, R, A), desc_receiving(R, arm_gap, _), release_maneuver(A, open_fingers).
candidate(7, release(hang, onto_end_effector))        :- sc(_, _, _, R, A), desc_receiving(R, rod_diameter, _), release_maneuver(A, hang).

% The receptacle: the object must fit in (rules 2 and 11).
rejected(7, release(open_fingers, into_receptacle), rule(11), (volume(V), opening(W, D))) :-
    candidate(7, release(open_fingers, into_receptacle)), sc(O, Or, S, R, _),
    not affords(O, fit_in(R), Or, S), geom_volume(O, V), opening(R, W, D).

% Xylo's arms: laid across them, the object must span the gap (Figure 4-18a-b).
rejected(7, release(open_fingers, onto_arms), criterion(xylo_lay_across),
         (largest_horizontal_dimension(L), needs(G + M))) :-
    candidate(7, release(open_fingers, onto_arms)), sc(O, Or, _, R, _), falls_between_arms(O, Or, R),
    geom_body_largest_horizontal_dimension(O, Or, L), desc_receiving(R, arm_gap, G), param(xylo_lay_margin, M).

% Xylo's end effector: only a ring can be looped over it (Figure 4-18c), and it must be hung by
% a ring without turning the object (Constraint 2): the ring is over the centre of mass, or a
% flexible member lets the rest hang below it (rule 5).
hang_ring(O, Or, P) :- sc(O, Or, _, R, _), affords(O, loop_over(R), Or, _), ring_feature(O, P), flexible(O).
hang_ring(O, Or, P) :- sc(O, Or, _, R, _), affords(O, loop_over(R), Or, _), ring_feature(O, P),
    geom_part_above_center_of_mass(O, Or, P).
rejected(7, release(hang, onto_end_effector), criterion(xylo_ring), (no_ring_feature,)) :-
    candidate(7, release(hang, onto_end_effector)), sc(O, _, _, _, _), not ring_feature(O, _).
rejected(7, release(hang, onto_end_effector), constraint(2), (needs_regrasp, ring_not_over_center_of_mass)) :-
    candidate(7, release(hang, onto_end_effector)), sc(O, Or, _, _, _), ring_feature(O, _), not hang_ring(O, Or, _).

% --- step 8: retract after delivery --------------------------------------------------------
% Both hands let go by moving apart (Table 4.2, maneuver 11); one hand withdraws upward.
candidate(8, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, outward).
candidate(8, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, upward), obs_hands(M, 1).

% --- what survives -------------------------------------------------------------------------
option(N, V) :- candidate(N, V), not rejected(N, V, _, _).
has_option(N) :- option(N, _).
impossible_at(N) :- sc(_, _, _, _, _), step(N), not has_option(N).
