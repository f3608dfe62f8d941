% Regrasping where tactile sensing allows it (section 7.2.2; Figure 3-1). The thesis forbids
% regrasps (Constraint 2) because "object regrasping requires precise coordination and sensing
% abilities" (section 3.3.3) that Nexi, sensing force only by her motors' current, lacks; "with
% enhanced tactile sensors, maneuvers like object re-grasping and re-orientation could be
% considered" (section 7.2.2). A manipulator whose descriptor declares tactile sensing in its
% end effectors may regrasp, and Figure 3-1's maneuver, regrasp to present a handle, joins its
% repertoire (kb/repertoire/filter.lp keeps it, as Constraint 2 no longer excludes it).
%
% The maneuver as a step-3 value, grasp(M, turn(Top, Free), 2): each hand takes one of two
% handles on opposite sides of the object (Figure 3-1a); once the object is lifted the hands turn
% it a quarter turn between them, about the horizontal axis across the handles' line, so that Top
% comes over its centre of mass and Free under it (b); the hand on Free lets go (c); the hand on
% Top carries the object hung from it and delivers it with Free left for the receiver (d).

%@ future_work(tactile_regrasp): A manipulator with tactile sensing in its hands may regrasp and turn the object it holds: Constraint 2 does not bind it (sections 3.3.3 and 7.2.2, Figure 3-1).
regrasps(A) :- manipulator(A), desc_tactile(A, end_effectors).

opposite_sides(pos_x, neg_x). opposite_sides(pos_y, neg_y).
opposite_sides(S, T) :- opposite_sides(T, S).
% handles on the x axis come over the centre by a turn about y, and the other way round
turned_about(x, y). turned_about(y, x).

grasp_form(A, grasp(M, turn(Top, Free), 2)) :- sc(O, Or, _, _, A), grasp_maneuver(A, M, turn, 2),
    grasp_handle(O, Top), grasp_handle(O, Free), geom_part_side(O, Or, Top, S), geom_part_side(O, Or, Free, T),
    opposite_sides(S, T), part_on_axis(O, Or, Top, Axis), turned_about(Axis, About),
    geom_part_over_com_after_turn(O, Or, Top, About, _).

regrasp(grasp(M, turn(Top, Free), 2)) :- candidate(3, grasp(M, turn(Top, Free), 2)).
% what the hands hold at the delivery: the top handle only (Constraint 5 asks about that moment)
covers(grasp(M, turn(Top, Free), 2), Top) :- regrasp(grasp(M, turn(Top, Free), 2)).
delivering_hands(V, 1) :- regrasp(V).
% the hands change at the regrasp, between the reaching steps (2-4) and the delivery (6-8)
hands_change(N1, N2) :- chosen(3, V), regrasp(V), step_hands(N1, _), step_hands(N2, _), N1 < 5, N2 > 5.

%@ criterion(regrasp_presents_a_handle): The regrasp turns the object to present a handle (Figure 3-1): it serves a receiver who must find a handle free (Constraint 5), and no other.
rejected(3, V, criterion(regrasp_presents_a_handle), (no_handle_to_present,)) :-
    regrasp(V), sc(O, _, _, R, _), not handle_must_stay_free(O, R).

%@ criterion(regrasp_wraps_the_handles): Each hand closes round a handle; round one lying on a surface support the fingers would pass under it, touching the support (Constraint 3).
rejected(3, grasp(M, turn(Top, Free), 2), constraint(3), (criterion(regrasp_wraps_the_handles), part(P), resting_on(S))) :-
    regrasp(grasp(M, turn(Top, Free), 2)), sc(O, Or, S, _, _), member_on_support(O, Or, S, P), regrasp_handle(Top, Free, P).
regrasp_handle(Top, Free, Top) :- regrasp(grasp(_, turn(Top, Free), 2)).
regrasp_handle(Top, Free, Free) :- regrasp(grasp(_, turn(Top, Free), 2)).

%@ criterion(regrasp_carry): After the turn one hand carries the object hung from the top handle, its weight straight below the grip (as Xylo's rod carries a ring, Figure 4-18c): the handle must be a thin member the fingers close round, through a hole a finger passes if it is a ring. The palm-area cut-off of grasp capacity (section 4.9.2) is for a hand that holds by closing on the object's surface; it does not bind a hand the object hangs from.
rejected(3, grasp(M, turn(Top, Free), 2), criterion(regrasp_carry), (part(Top), not_a_thin_member)) :-
    regrasp(grasp(M, turn(Top, Free), 2)), sc(O, _, _, _, _), not thin_member(O, Top).
rejected(3, grasp(M, turn(Top, Free), 2), criterion(regrasp_carry), (part(Top), hole(Inner), finger(F))) :-
    regrasp(grasp(M, turn(Top, Free), 2)), sc(O, _, _, _, _), geom_ring(O, Top, Inner, _, _),
    param(finger_thickness, F), Inner < F.

%@ criterion(regrasp_room): At the turn one hand rises above the centre of mass by the top handle's height over it and the other falls as far below it: both hands, a palm's width each, must fit inside the safe vertical range H (section 4.9.1).
rejected(3, grasp(M, turn(Top, Free), 2), criterion(regrasp_room), (turn_span(2 * Rise + W), range(High - Low))) :-
    regrasp(grasp(M, turn(Top, Free), 2)), sc(O, Or, _, _, A), part_on_axis(O, Or, Top, Axis), turned_about(Axis, About),
    geom_part_over_com_after_turn(O, Or, Top, About, Rise), hand_height(A, W), safe_range(A, Low, High),
    2 * Rise + W > High - Low.

%@ criterion(regrasp_follows_approach): The hands take the two handles from the sides the approach direction presents to them (as pressing does, criterion(grasp_follows_approach)): the handles lie on the axis across the robot.
clash(criterion(regrasp_follows_approach), (approach(X), handles_along(Axis))) :-
    chosen(1, approach(X)), chosen(3, grasp(_, turn(Top, _), 2)), sc(O, Or, _, _, _), part_on_axis(O, Or, Top, Axis),
    not lateral_axis(X, Axis).

%@ criterion(regrasp_one_hand): After the regrasp one hand carries and delivers the object (Figure 3-1c-d): the delivery steps use one hand, the reaching steps both.
clash(criterion(regrasp_one_hand), (step(3), step(N))) :-
    chosen(3, V), regrasp(V), delivering_hands(V, H), step_hands(N, K), N >= 5, H != K.
