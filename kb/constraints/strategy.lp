% The criteria a strategy must meet (sections 4.2, 4.6-4.9, Table 3.3), applied to the step
% candidates of kb/strategies/steps.lp. A criterion does not forbid: it derives
%   rejected(Step, Value, Label, Detail)   a step value that cannot be used in this scene
%   clash(Label, Detail)                    a chosen combination of values that does not fit
% with its label and the facts that triggered it, so `manip explain` can show why and
% kb/strategies/generate.lp turns clashes into integrity constraints. The capability criteria
% behind several of them (reach, grasp capacity, Xylo's arm gap, receptacle clearance) are
% defined in capability.lp; Table 3.3's constraints in table_3_3.lp.

% --- step values -------------------------------------------------------------------------
same_plan_from_all_sides(O, Or) :- sc(O, Or, _, _, _), desc_same_approach(O, side, front).
same_plan_from_all_sides(O, Or) :- sc(O, Or, _, _, _), geom_footprint_symmetric(O, Or).
direction_does_not_matter(O, Or, S) :- sc(O, Or, S, _, _), same_plan_from_all_sides(O, Or).
direction_does_not_matter(O, Or, S) :- sc(O, Or, S, _, _), hanging(S).

%@ criterion(approach_equivalence): The robot approaches from "any direction" when the approach does not matter: the object looks the same from every side (Appendix B, Table 4.1) or it hangs (section 6.2.4); otherwise it chooses the front or the side (Appendix B).
rejected(1, approach(any), criterion(approach_equivalence), (approach_matters,)) :-
    sc(O, Or, S, _, _), not direction_does_not_matter(O, Or, S).
rejected(1, approach(X), criterion(approach_equivalence), (same_from_every_side,)) :-
    sc(O, Or, S, _, _), same_plan_from_all_sides(O, Or), object_approach(X), X != any.

%@ criterion(extension_direction): The hands extend forward to an object on a surface; to a hung object they may also reach upward (Tables 6.2 and 6.4).
rejected(2, extend(upward, H), criterion(extension_direction), (resting_on(S),)) :-
    candidate(2, extend(upward, H)), sc(_, _, S, _, _), surface(S).

% Reach (kb/constraints/capability.lp): every grasp needs the object within H; hands that close
% or press at its middle or top need room there too (a scoop's palms go in at its bottom instead).
rejected(3, V, Label, Detail) :- candidate(3, V), grasp_height(V, At), At != bottom, sc(O, Or, S, _, A),
    out_of_reach(A, O, Or, S, Label, Detail).
rejected(3, V, criterion(reach), Detail) :- candidate(3, V), grasp_height(V, bottom), sc(O, Or, S, _, A),
    out_of_reach(A, O, Or, S, criterion(reach), Detail).

%@ criterion(scoop_reach): A scoop's palms go in at the object's bottom, where it meets its support: the bottom must lie inside the safe vertical range H (section 4.9.1).
rejected(3, grasp(M, under, 2), criterion(scoop_reach), (bottom(B), range_low(Low))) :-
    candidate(3, grasp(M, under, 2)), sc(O, Or, S, _, A), object_span(O, Or, S, B, _), safe_range(A, Low, _), B < Low.

%@ criterion(scoop_needs_an_undercut): Flat palms slid in along the support meet a face that rests flat on it square on, and push the object along it (rule 6); they get in under an object only where its bottom curves up from the support (what rolls, rule 9), and lift it as they close.
rejected(3, grasp(M, under, 2), criterion(scoop_needs_an_undercut), (rule(6), rests_on_flat_face)) :-
    candidate(3, grasp(M, under, 2)), sc(O, Or, _, _, _), geom_rests_on_flat_face(O, Or).

%@ criterion(scoop_from_a_surface): A scoop lifts from below what rests on a surface support; a hung object hangs from its support, which lifting does not undo (a hung object is taken off downward, criterion(retract_direction)).
rejected(3, grasp(M, under, 2), criterion(scoop_from_a_surface), (hanging_from(S),)) :-
    candidate(3, grasp(M, under, 2)), sc(_, _, S, _, _), hanging(S).

% What makes a grasp of the object unfit for the agent who would grasp, wherever the object is
% (on its support or held up by another robot, kb/strategies/robot_hand_over.lp):
%   grasp_unfit(Agent, Grasp, Label, Detail)
rejected(3, V, Label, Detail) :- candidate(3, V), sc(_, _, _, _, A), grasp_unfit(A, V, Label, Detail).

% Grasp capacity: a one-handed grasp needs a part small enough for one palm.
grasp_unfit(A, grasp(M, part(P), 1), criterion(grasp_capacity), (palm_area(Palm), grasped_area(Area))) :-
    grasp_form(A, grasp(M, part(P), 1)), sc(O, _, _, _, _), hands_needed(A, O, P, 2),
    desc_palm_area(A, Palm), grasp_area(A, O, P, Area).

%@ criterion(press_height): Pressing an object between the hands needs faces at least min_press_height tall; a thinner object resting on a surface, or a thinner member lying on it, can only be pressed by touching the surface (Constraint 3).
press_target(lateral(X)) :- object_approach(X).
press_target(top).
% the height of the faces two hands would press off a surface: the object's, or the member's
pressed_height(grasp(M, T, 2), vertical_dimension(D), D) :-
    candidate(3, grasp(M, T, 2)), press_target(T), sc(O, Or, S, _, _), surface(S), geom_vertical_dimension(O, Or, D).
pressed_height(grasp(M, part(P), 2), thickness(D), D) :-
    candidate(3, grasp(M, part(P), 2)), sc(O, Or, S, _, _), member_on_support(O, Or, S, P), geom_part_thickness(O, P, D).
rejected(3, V, constraint(3), (criterion(press_height), Height)) :-
    pressed_height(V, Height, D), param(min_press_height, Min), D < Min.

%@ criterion(press_across_a_flexible_member): Two hands pressing an object between them squeeze what lies between them; rigid parts joined by a flexible member move within its limits when pushed together (rule 5), so pressing an object made of two or more of them holds none.
rigid_part(O, P) :- desc_part(O, P), not desc_part_flexible(O, P).
joined_parts(O) :- flexible(O), rigid_part(O, P), rigid_part(O, Q), P < Q.
grasp_unfit(A, grasp(M, T, 2), rule(5), (criterion(press_across_a_flexible_member),)) :-
    grasp_form(A, grasp(M, T, 2)), press_target(T), sc(O, _, _, _, _), joined_parts(O).

%@ criterion(press_opposite_contacts): Two hands pressing an object meet it where it stands out most toward each of them; friction holds it between them only if those two places face each other, the line between them within the friction cone of the press (the antipodal grasp condition); else the two pushes turn it or squeeze it out from between the hands (Figure 4-20: how the hands meet the faces decides whether the object slips or turns).
grasp_unfit(A, grasp(M, lateral(X), 2), criterion(press_opposite_contacts), (press_along(Axis), offset(R), friction(F))) :-
    grasp_form(A, grasp(M, lateral(X), 2)), sc(O, Or, _, _, _), lateral_axis(X, Axis),
    geom_press_offset(O, Or, Axis, R), param(press_friction, F), R > F.

%@ criterion(wrap_on_support): A power grab wraps the fingers round a thin member; round one that lies on a surface support they would pass under it, touching the support (Constraint 3). A flexible member of an object on a surface lies on it (it cannot hold itself up, rule 3); so does a ring lying at the object's bottom.
member_on_support(O, Or, S, P) :- sc(O, Or, S, _, _), surface(S), desc_part_flexible(O, P).
member_on_support(O, Or, S, P) :- sc(O, Or, S, _, _), surface(S), thin_member(O, P), geom_part_at_bottom(O, Or, P).
rejected(3, grasp(M, part(P), 1), constraint(3), (criterion(wrap_on_support), resting_on(S))) :-
    candidate(3, grasp(M, part(P), 1)), sc(O, Or, S, _, _), member_on_support(O, Or, S, P).

%@ criterion(push_needs_a_surface): Push and collect slides the object across its support (rule 6): it needs a flat face resting on a surface support.
rejected(3, grasp(M, ends, 2), criterion(push_needs_a_surface), (rule(6), support(S))) :-
    candidate(3, grasp(M, ends, 2)), sc(O, Or, S, _, _), not affords(O, slide_when_pushed, Or, S).

% The receptacle: the grasp must let the hands carry the object over its rim inside H.
rejected(3, V, criterion(receptacle_clearance), (grasp_at(At), rim_height(Rim), range_high(High))) :-
    candidate(3, V), grasp_height(V, At), sc(O, Or, _, R, A), receptacle(R), desc_height(R, Rim),
    safe_range(A, _, High), not clears_receptacle(A, O, Or, R, At).

%@ criterion(lift_room): Lifting an object off a surface raises the hands that hold it, and H confines the whole hand (section 4.9.1; Figure 4-15's arc "extends to the ends of her end effectors"): closed around its mid-height (Figure 4-16b), the hands need room to rise inside H above the half palm.
% Not for a grasp at the top: Figure 4-20b has Nexi press the training box's top edges, at 47 in
% on our 29 in table, above H, so H as the thesis applies it does not bind that grasp (docs/decisions.md).
rejected(3, V, criterion(lift_room), (grasp_height(Mid), hands_top(Mid + W / 2), range_high(High))) :-
    candidate(3, V), grasp_height(V, middle), sc(O, Or, S, _, A), surface(S), mid_height(O, Or, S, Mid),
    hand_height(A, W), safe_range(A, _, High), Mid + W / 2 >= High.

% Constraint 5: a human receiver must find a handle free.
rejected(3, V, constraint(5), (no_handle_left_free,)) :-
    candidate(3, V), sc(O, _, _, R, _), handle_must_stay_free(O, R), not handle_left_free(V).
handle_must_stay_free(O, R) :- sc(O, _, _, R, _), human(R), grasp_handle(O, _).

%@ criterion(retract_direction): The hands retract upward to lift an object off a surface and downward to take it off a hanging support (Tables 4.1 and 6.1-6.4).
rejected(4, retract(M), criterion(retract_direction), (resting_on(S),)) :-
    candidate(4, retract(M)), obs_direction(M, downward), sc(_, _, S, _, _), surface(S).
rejected(4, retract(M), criterion(retract_direction), (hanging_from(S),)) :-
    candidate(4, retract(M)), obs_direction(M, upward), sc(_, _, S, _, _), hanging(S).

%@ criterion(receiver_approach): A receiver is approached as its descriptor says: humans and Xylo from the front (social(front_approach); section 6.2.2), a receptacle from any direction (Table 4.1).
rejected(5, approach(any), criterion(receiver_approach), (social(front_approach),)) :- sc(_, _, _, R, _), human(R).
rejected(5, approach(any), criterion(receiver_approach), (approach(front),)) :-
    sc(_, _, _, R, _), not human(R), desc_receiving(R, approach, front).
rejected(5, approach(front), criterion(receiver_approach), (approach(any),)) :-
    sc(_, _, _, R, _), desc_receiving(R, approach, any).

% The receptacle: the object must fit in (rules 2 and 11), however it is let go into it.
rejected(7, release(M, into_receptacle), rule(11), (volume(V), opening(W, D))) :-
    candidate(7, release(M, into_receptacle)), sc(O, Or, S, R, _),
    not affords(O, fit_in(R), Or, S), geom_volume(O, V), opening(R, W, D).

% Xylo's arms: laid across them, the object must span the gap (Figure 4-18a-b).
rejected(7, release(open_fingers, onto_arms), criterion(xylo_lay_across),
         (largest_horizontal_dimension(L), needs(G + M))) :-
    candidate(7, release(open_fingers, onto_arms)), sc(O, Or, _, R, _), falls_between_arms(O, Or, R),
    geom_body_largest_horizontal_dimension(O, Or, L), desc_receiving(R, arm_gap, G), param(xylo_lay_margin, M).

rejected(7, release(hang, onto_end_effector), criterion(xylo_ring), (no_ring_feature,)) :-
    candidate(7, release(hang, onto_end_effector)), sc(O, _, _, _, _), not ring_feature(O, _).
rejected(7, release(hang, onto_end_effector), constraint(2), (needs_regrasp, ring_not_over_center_of_mass)) :-
    candidate(7, release(hang, onto_end_effector)), sc(O, Or, _, _, A), ring_feature(O, _), not hang_ring(O, Or, _),
    not regrasps(A).
%@ criterion(hang_ring_as_found): A manipulator that may regrasp turns the object only to present a handle, and then holds the ring it brings over the centre of mass (kb/strategies/regrasp.lp): it hangs an object by a ring over the centre of mass as found, like any other.
rejected(7, release(hang, onto_end_effector), criterion(hang_ring_as_found), (ring_not_over_center_of_mass,)) :-
    candidate(7, release(hang, onto_end_effector)), sc(O, Or, _, _, A), ring_feature(O, _), not hang_ring(O, Or, _),
    regrasps(A).

% --- combinations of step values ---------------------------------------------------------
%@ criterion(same_hands): The hands that extend, grasp, retract, deliver and withdraw are the same hands: one or both throughout (section 4.2).
% (a regrasp changes them once, kb/strategies/regrasp.lp)
clash(criterion(same_hands), (step(N1), step(N2))) :- step_hands(N1, H1), step_hands(N2, H2), N1 < N2, H1 != H2,
    not hands_change(N1, N2).

%@ criterion(grasp_follows_approach): Pressing between the hands meets the faces that the approach direction presents (Scenarios A and C); at a hand-over the receiving robot, face to face with the giver, meets the same faces (section 7.3.2).
pressed_faces(Y) :- chosen(3, grasp(_, lateral(Y), _)).
pressed_faces(Y) :- chosen(7, release(_, to_grasp(grasp(_, lateral(Y), _)))).
clash(criterion(grasp_follows_approach), (approach(X), grasp_faces(Y))) :-
    chosen(1, approach(X)), pressed_faces(Y), X != Y.

%@ criterion(press_both_sides): Two hands press a thin member between them from its two sides; a member joined to the rest of a rigid object has the object's body on the side it sticks out from, where no hand fits, so the hands press it across that direction (Table 4.3 b, d press the ring on rope's free ring and rope; the box with handles, Scenarios A-C). A flexible member lying on a surface runs along the object's longer horizontal side: pressed along its run, the hands meet its ends and it buckles between them (rule 5), so they press it across its run.
clash(criterion(press_both_sides), (approach(X), part(P))) :-
    chosen(1, approach(X)), chosen(3, grasp(_, part(P), 2)), sc(O, Or, _, _, _), rigid(O), thin_member(O, P),
    desc_part(O, Q), Q != P, lateral_axis(X, Axis), part_on_axis(O, Or, P, Axis).
clash(criterion(press_both_sides), (approach(X), part(P))) :-
    chosen(1, approach(X)), chosen(3, grasp(_, part(P), 2)), sc(O, Or, S, _, _), desc_part_flexible(O, P),
    member_on_support(O, Or, S, P), lateral_axis(X, Axis), lying_along(O, Or, Axis).
lying_along(O, Or, x) :- geom_dimensions(O, Or, X, Y, _), X > Y.
lying_along(O, Or, y) :- geom_dimensions(O, Or, X, Y, _), Y > X.

%@ criterion(toss_from_open_palms): A toss throws what lies on open, flat palms (Figure 4-4a): the object must have been scooped onto them, not held by closed fingers or pressed between the hands.
clash(criterion(toss_from_open_palms), (grasp(M),)) :-
    chosen(7, release(toss, _)), chosen(3, grasp(M, T, _)), T != under.

%@ criterion(hang_needs_a_free_ring): To be hung on an end effector the object keeps a ring whose hole the rod can pass: one the hands do not hold (Scenario B), or one wide enough for the rod beside the fingers (Table 4.3: the ring on rope held at its ring).
ring_free_for_hanging(V) :- chosen(3, V), sc(O, Or, _, _, _), hang_ring(O, Or, P), not covers(V, P).
ring_free_for_hanging(V) :- chosen(3, V), sc(O, Or, _, R, _), hang_ring(O, Or, P), covers(V, P),
    geom_ring(O, P, Inner, _, _), desc_receiving(R, rod_diameter, D), param(finger_thickness, F), Inner >= D + 2 * F.
clash(criterion(hang_needs_a_free_ring), (no_ring_left_free,)) :-
    chosen(7, release(hang, _)), chosen(3, V), not ring_free_for_hanging(V).
