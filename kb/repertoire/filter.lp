% Figure 4-5: deriving a manipulator's repertoire from the human pilot maneuvers. A maneuver
% is invalid for an agent when it needs a capability the agent's descriptor lacks; one that
% needs a regrasp is replaced by its alternative when the alternative is valid, else invalid.

%@ figure_4_5(whole_body): A grasp that requires whole-body manipulation is invalid for an agent without whole-body tactile sensing (Figure 4-5, lines 1-2 and 5).
invalid(A, M, figure_4_5(whole_body), (lacks(tactile_whole_body),)) :-
    manipulator(A), obs_requires(M, whole_body_manipulation), not desc_tactile(A, whole_body).

%@ figure_4_5(whole_arm): A grasp that requires whole-arm manipulation is invalid for an agent without whole-arm tactile sensing (Figure 4-5, lines 3 and 5).
invalid(A, M, figure_4_5(whole_arm), (lacks(tactile_whole_arm),)) :-
    manipulator(A), obs_requires(M, whole_arm_manipulation), not desc_tactile(A, whole_arm).

%@ figure_4_5(flat_palm): A grasp that requires flat, open-palmed hands is invalid for an agent whose palms do not open flat (Figure 4-5, lines 4-5).
invalid(A, M, figure_4_5(flat_palm), (lacks(palm_opens_flat),)) :-
    manipulator(A), obs_requires(M, flat_open_palm), not desc_palm_opens_flat(A).

%@ figure_4_5(behind_human): A navigation that requires approaching a human from behind is invalid for the robot (Figure 4-5, lines 7-9).
invalid(A, M, figure_4_5(behind_human), (social(no_approach_from_behind),)) :-
    manipulator(A), invalid_navigation(M).

%@ figure_4_5(range_of_motion): A maneuver that lifts the object above the head is invalid for an agent whose safe vertical range ends below its height (section 4.3: the filter considers the arm's range of motion).
invalid(A, M, figure_4_5(range_of_motion), (range_top(Top), height(H))) :-
    manipulator(A), obs_requires(M, reach_above_head), desc_reach(A, Range, Start), desc_height(A, H),
    Top = Range + Start, Top < H.

%@ figure_4_5(hands): A maneuver that needs more hands than the agent has arms is invalid.
invalid(A, M, figure_4_5(hands), (hands(N), arms(K))) :-
    manipulator(A), obs_hands(M, N), desc_arms(A, K), N > K.

%@ figure_4_5(regrasp): A maneuver that requires a regrasp uses an alternative maneuver where one is valid, else it is invalid (Figure 4-5, lines 11-16; Constraint 2).
replaced_by(A, M, Alt) :- excluded_maneuver(A, M, constraint(2), _), obs_alternative(M, Alt), valid(A, Alt).
invalid(A, M, figure_4_5(regrasp), (constraint(2), no_alternative)) :-
    excluded_maneuver(A, M, constraint(2), _), not replaced_by(A, M, _).

valid(A, M) :- manipulator(A), obs_maneuver(M), not invalid(A, M, _, _), not excluded_maneuver(A, M, constraint(2), _).

% The repertoire: each valid maneuver under its robot name, in the order of the observations.
% Navigation is kept apart (approach directions are steps 1 and 5 of a strategy, not maneuvers).
% A maneuver is named by its robot translation, or by its observed label when it has none.
named(M) :- obs_robot_maneuver(M, _).
maneuver_name(M, Name) :- obs_robot_maneuver(M, Name).
maneuver_name(M, Name) :- obs_label(M, Name), not named(M).
repertoire(A, Name, M) :- valid(A, M), not obs_kind(M, navigation), maneuver_name(M, Name).
repertoire(A, Name, M) :- replaced_by(A, M, Alt), maneuver_name(Alt, Name).
repertoire_navigation(A, M) :- valid(A, M), obs_kind(M, navigation).
repertoire_order(A, Name, N) :- repertoire(A, Name, _), N = #min { K, M : repertoire(A, Name, M), obs_order(M, K) }.
