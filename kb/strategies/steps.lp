% The candidate values of each step for the scene being planned, and what the criteria need
% to know about them (which handles a grasp covers, where it holds the object, which ring it
% can hang by). The criteria that reject candidates are in kb/constraints/strategy.lp;
% option/2 is what survives them.

% Shorthands for the scene.
sc(O, Or, S, R, A) :- planning_scene(O, Or, S, R, A).

% --- step 1: approach the object -----------------------------------------------------------
candidate(1, approach(X)) :- sc(_, _, _, _, _), object_approach(X).

% --- step 2: extend the hands toward the object --------------------------------------------
candidate(2, extend(D, H)) :- sc(_, _, _, _, _), reach_extension(D), hands(H).

% --- step 3: the grasp --------------------------------------------------------------------
% Targets: the two faces the hands meet (lateral), a thin member or a compact part (part(P)),
% the object's top, or one end and then the other (push and collect). The forms are an agent's:
% the manipulator's here, a robot receiver's at the hand-over (kb/strategies/robot_hand_over.lp).
grasping_agent(A) :- plan_manipulator(A).
grasp_maneuver(A, M, Style, H) :- grasping_agent(A), valid(A, M), obs_kind(M, grasp),
    obs_grasp_style(M, Style), obs_hands(M, H), Style != closure.
grasp_form(A, grasp(M, lateral(X), 2)) :- grasp_maneuver(A, M, press, 2), object_approach(X).
grasp_form(A, grasp(M, top, 2))        :- grasp_maneuver(A, M, press, 2).
grasp_form(A, grasp(M, part(P), 2))    :- sc(O, _, _, _, _), grasp_maneuver(A, M, press, 2), thin_member(O, P).
grasp_form(A, grasp(M, part(P), 1))    :- sc(O, _, _, _, _), grasp_maneuver(A, M, wrap, 1), desc_part(O, P).
grasp_form(A, grasp(M, ends, 2))       :- grasp_maneuver(A, M, push, 2).
% A scoop: both palms, open flat, go in under the object from its two sides and lift it on them
% (Figure 4-4b); only an agent whose palms open flat keeps it (kb/repertoire/filter.lp).
grasp_form(A, grasp(M, under, 2))      :- grasp_maneuver(A, M, scoop, 2).
candidate(3, V) :- sc(_, _, _, _, A), grasp_form(A, V).

grasp_height(grasp(M, top, H), top) :- candidate(3, grasp(M, top, H)).
grasp_height(grasp(M, under, H), bottom) :- candidate(3, grasp(M, under, H)).
grasp_height(grasp(M, T, H), middle) :- candidate(3, grasp(M, T, H)), T != top, T != under.

% Which handles a grasp covers: the lateral faces meet the parts on their side of the object.
lateral_axis(front, x). lateral_axis(side, y). lateral_axis(any, x). lateral_axis(any, y).
part_on_axis(O, Or, P, x) :- geom_part_side(O, Or, P, (pos_x; neg_x)).
part_on_axis(O, Or, P, y) :- geom_part_side(O, Or, P, (pos_y; neg_y)).
grasp_handle(O, P) :- sc(O, _, _, _, _), desc_part_role(O, P, (handle; ring)).
covers(grasp(M, lateral(X), H), P) :- candidate(3, grasp(M, lateral(X), H)), sc(O, Or, _, _, _),
    grasp_handle(O, P), lateral_axis(X, Axis), part_on_axis(O, Or, P, Axis).
covers(grasp(M, top, H), P) :- candidate(3, grasp(M, top, H)), sc(O, Or, _, _, _), grasp_handle(O, P), geom_part_at_top(O, Or, P).
covers(grasp(M, part(P), H), P) :- candidate(3, grasp(M, part(P), H)).
% Which handles a grasp leaves free, wholly or in part: one it does not cover, or one a single
% hand holds (Table 4.3, strategy c: part of the handle stays free); a handle both hands hold
% has no part free (strategy d: "it does not leave any part of the handle free to grab").
part_left_free(V, P) :- candidate(3, V), sc(O, _, _, _, _), grasp_handle(O, P), not covers(V, P).
part_left_free(grasp(M, part(P), 1), P) :- candidate(3, grasp(M, part(P), 1)), grasp_handle(_, P).
handle_left_free(V) :- part_left_free(V, _).

% --- step 4: retract the hands with the object ----------------------------------------------
candidate(4, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, (upward; downward)).

% --- step 5: approach the receiver ---------------------------------------------------------
candidate(5, approach(X)) :- sc(_, _, _, _, _), receiver_approach(X).

% --- step 6: extend for delivery -----------------------------------------------------------
candidate(6, extend(D, H)) :- sc(_, _, _, _, _), delivery_extension(D), hands(H).

% --- step 7: release to the receiver -------------------------------------------------------
release_maneuver(A, M) :- plan_manipulator(A), valid(A, M), obs_kind(M, release).
candidate(7, release(open_fingers, into_receptacle)) :- sc(_, _, _, R, A), receptacle(R), release_maneuver(A, open_fingers).
candidate(7, release(open_fingers, into_hands))      :- sc(_, _, _, R, A), human(R), release_maneuver(A, open_fingers).
candidate(7, release(open_fingers, onto_arms))       :- sc(_, _, _, R, A), desc_receiving(R, arm_gap, _), release_maneuver(A, open_fingers).
candidate(7, release(hang, onto_end_effector))        :- sc(_, _, _, R, A), desc_receiving(R, rod_diameter, _), release_maneuver(A, hang).
% A toss puts the object in flight from open palms (Figure 4-4a): into a receptacle only. A human
% is handed an object and takes it (section 4.6.2); Xylo's arms and rod catch nothing thrown.
candidate(7, release(toss, into_receptacle))          :- sc(_, _, _, R, A), receptacle(R), release_maneuver(A, toss).

% Xylo's end effector: only a ring can be looped over it (Figure 4-18c), and it must be hung by
% a ring without turning the object (Constraint 2): the ring is over the centre of mass, or a
% flexible member lets the rest hang below it (rule 5).
hang_ring(O, Or, P) :- sc(O, Or, _, R, _), affords(O, loop_over(R), Or, _), ring_feature(O, P), flexible(O).
hang_ring(O, Or, P) :- sc(O, Or, _, R, _), affords(O, loop_over(R), Or, _), ring_feature(O, P),
    geom_part_above_center_of_mass(O, Or, P).

% --- step 8: retract after delivery --------------------------------------------------------
% Both hands let go by moving apart (Table 4.2, maneuver 11); one hand withdraws upward.
candidate(8, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, outward).
candidate(8, retract(M)) :- sc(_, _, _, _, A), valid(A, M), obs_kind(M, retract), obs_direction(M, upward), obs_hands(M, 1).

% --- what survives -------------------------------------------------------------------------
option(N, V) :- candidate(N, V), not rejected(N, V, _, _).
% A rejected value lifted (manip simcheck --all): an option anyway, so that physics can judge
% the strategies that use it. Off in every other query.
#external lifted(N, V) : candidate(N, V).
option(N, V) :- candidate(N, V), lifted(N, V).
has_option(N) :- option(N, _).
impossible_at(N) :- sc(_, _, _, _, _), step(N), not has_option(N).
