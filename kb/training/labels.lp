% The labels of the shipped training trials (kb/training/appendix_a_trials.csv), authored from
% the thesis's narrative of section 4.10.1: every maneuver of the repertoire is tried on each
% Appendix A scene, three trials, and the set is labelled S = 0 (fails), 1 (possible but
% unstable) or 2 (succeeds with little instability).
%
%   training_label(Step, Value, S, Label)   the label of trying Value at Step in the scene
%
% Trained steps are those a training scene has: the extension (2), the grasp (3) and the
% retraction with the object (4). The approach and the delivery steps need a receiver and are
% learned from the self-exploration's deliveries and from executions. `manip trials author`
% regenerates the dataset from these rules; a label marked unauthored/1 authors no trial (it
% would only restate a rejection, or its threshold was chosen to produce a table): the
% self-exploration tries those values in physics and compares what it finds with the label.
% Tests check the shipped file matches the rules.

trained_step(2; 3; 4).

% The grasp presses the faces the approach presents (criterion(grasp_follows_approach)).
training_approach(any) :- training_scene(_, _, _, _), option(1, approach(any)).
training_approach(X) :- training_scene(_, _, _, _), scope(approach, X), not option(1, approach(any)).
lateral_grasp(grasp(M, lateral(X), H), X) :- candidate(3, grasp(M, lateral(X), H)).

training_value(N, V) :- training_scene(_, _, _, _), trained_step(N), candidate(N, V), N != 3.
training_value(3, V) :- training_scene(_, _, _, _), candidate(3, V), not lateral_grasp(V, _).
training_value(3, V) :- training_scene(_, _, _, _), lateral_grasp(V, X), training_approach(X).
tried_ok(N, V) :- training_value(N, V), not rejected(N, V, _, _).

%@ training(ruled_out): A step value that a criterion rejects in the scene is expected to fail when tried: S = 0 (Figure 4-20a: one hand cannot pick up the box, as criterion(grasp_capacity) also says). No trial is authored with this label: it would only restate the rejection. The self-exploration tries the value in physics and compares what it finds with this S.
training_label(N, V, 0, training(ruled_out)) :- training_value(N, V), rejected(N, V, _, _).
unauthored(training(ruled_out)).

%@ training(few_contact_points): Two palms pressing a member thinner than min_press_thickness touch it at few points: possible but likely to fail, S = 1 (Figure 4-20b). No trial is authored with this label: its threshold was chosen to give Table 4.3's bin column; physics's trials decide instead.
training_label(3, grasp(M, part(P), 2), 1, training(few_contact_points)) :-
    tried_ok(3, grasp(M, part(P), 2)), training_scene(O, _, _, _), member_thickness(O, P, T),
    param(min_press_thickness, Min), T < Min.
unauthored(training(few_contact_points)).

%@ training(edge_contact): Pressed between two palms at its top, an object is held by its upper edges, few contact points: S = 1 (Figure 4-20b against 4-20c, where the palms meet the faces).
training_label(3, grasp(M, top, 2), 1, training(edge_contact)) :- tried_ok(3, grasp(M, top, 2)).

%@ training(lever_in_one_hand): One hand holding a rigid ring at its rim carries the ring's centre a mean radius away; beyond max_hand_lever the ring twists in the U-shaped hand: S = 1 (section 4.10.1: "potential instabilities between the object and the robot's end effectors"). A flexible member instead lets the load hang below the hand (rule 5). No trial is authored with this label: its threshold was chosen to give Table 4.3's bin column; physics's trials decide instead.
training_label(3, grasp(M, part(P), 1), 1, training(lever_in_one_hand)) :-
    tried_ok(3, grasp(M, part(P), 1)), training_scene(O, _, _, _), geom_ring(O, P, Inner, Outer, _),
    not desc_part_flexible(O, P), param(max_hand_lever, Lever), (Inner + Outer) / 4 > Lever.
unauthored(training(lever_in_one_hand)).

unstable(N, V) :- training_label(N, V, 1, _).

%@ training(stable): Every other value no criterion rejects succeeds with little instability: S = 2 (Figure 4-20c).
training_label(N, V, 2, training(stable)) :- tried_ok(N, V), not unstable(N, V).

