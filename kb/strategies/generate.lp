% Strategy generation: one option per step, tied together across steps. With the external
% atom `generating` true, every answer set is one feasible 8-step strategy; false (the
% explanation mode), the rules below only derive which pairs of options clash.

#external generating.
% With `allow_clashes` true the clashes are derived rather than forbidden: `manip explain
% --strategy` uses it to say which cross-step criteria a given strategy breaks.
#external allow_clashes.

{ chosen(N, V) : option(N, V) } = 1 :- step(N), generating, sc(_, _, _, _, _).

step_hands(2, H) :- chosen(2, extend(_, H)).
step_hands(3, H) :- chosen(3, grasp(_, _, H)).
step_hands(4, H) :- chosen(4, retract(M)), obs_hands(M, H).
step_hands(6, H) :- chosen(6, extend(_, H)).
step_hands(8, H) :- chosen(8, retract(M)), obs_hands(M, H).

%@ criterion(same_hands): The hands that extend, grasp, retract, deliver and withdraw are the same hands: one or both throughout (section 4.2).
clash(criterion(same_hands), (step(N1), step(N2))) :- step_hands(N1, H1), step_hands(N2, H2), N1 < N2, H1 != H2.

%@ criterion(grasp_follows_approach): Pressing between the hands meets the faces that the approach direction presents (Scenarios A and C).
clash(criterion(grasp_follows_approach), (approach(X), grasp_faces(Y))) :-
    chosen(1, approach(X)), chosen(3, grasp(_, lateral(Y), _)), X != Y.

%@ criterion(hang_needs_a_free_ring): To be hung on an end effector the object keeps a ring whose hole the rod can pass: one the hands do not hold (Scenario B), or one wide enough for the rod beside the fingers (Table 4.3: the ring on rope held at its ring).
ring_free_for_hanging(V) :- chosen(3, V), sc(O, Or, _, _, _), hang_ring(O, Or, P), not covers(V, P).
ring_free_for_hanging(V) :- chosen(3, V), sc(O, Or, _, R, _), hang_ring(O, Or, P), covers(V, P),
    geom_ring(O, P, Inner, _, _), desc_receiving(R, rod_diameter, D), param(finger_thickness, F), Inner >= D + 2 * F.
clash(criterion(hang_needs_a_free_ring), (no_ring_left_free,)) :-
    chosen(7, release(hang, _)), chosen(3, V), not ring_free_for_hanging(V).

:- clash(_, _), not allow_clashes.

% Output of a plan: the chosen value and its wording for every step.
plan_step(N, V, Text) :- chosen(N, V), wording(N, V, Text).
