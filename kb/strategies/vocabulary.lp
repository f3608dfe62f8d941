% The vocabulary of a strategy (section 4.2): eight steps, the values each can take, and the
% thesis's wording of each value (Tables 4.1 and 6.1-6.4).
%
% A scene to plan is given as scope(object, O), scope(orientation, Or), scope(support, S),
% scope(receiver, R) and optionally scope(manipulator, A) (default below).

default_manipulator(nexi).
plan_manipulator(A) :- scope(manipulator, A).
plan_manipulator(A) :- default_manipulator(A), not scoped(manipulator).
planning_scene(O, Or, S, R, A) :- scope(object, O), scope(orientation, Or), scope(support, S),
    scope(receiver, R), plan_manipulator(A), config(O, Or, S), receiver(R), manipulator(A).

step(1..8).
step_name(1, "Navigation approach direction to object").
step_name(2, "Animation playback for hand extension").
step_name(3, "IK grasp maneuver").
step_name(4, "Animation playback for hand retraction").
step_name(5, "Navigation approach direction to receiver agent").
step_name(6, "Animation playback for hand extension").
step_name(7, "IK release maneuver").
step_name(8, "Animation playback for hand retraction").

hands(1; 2).

% Steps 1 and 5: approach directions.
object_approach(front; side; any).
wording(1, approach(front), "Approach object from the front").
wording(1, approach(side), "Approach object from the side").
wording(1, approach(any), "Approach object from any direction").
receiver_approach(front; any).
wording(5, approach(front), "Approach receiver from the front").
wording(5, approach(any), "Approach receiver from any direction").

% Steps 2 and 6: extending the hands, one or both.
reach_extension(forward; upward).
delivery_extension(upward; outward).
wording(2, extend(forward, 1), "Extend forward with one hand").
wording(2, extend(forward, 2), "Extend forward with both hands").
wording(2, extend(upward, 1), "Extend upward with one hand").
wording(2, extend(upward, 2), "Extend upward with both hands").
wording(6, extend(upward, 1), "Extend upwards with one hand").
wording(6, extend(upward, 2), "Extend upwards with both hands").
wording(6, extend(outward, 1), "Extend outwards with one hand").
wording(6, extend(outward, 2), "Extend outwards with both hands").

% Steps 3, 4, 7 and 8 are maneuvers of the manipulator's repertoire, worded by their names.
wording(3, grasp(M, T, H), Name) :- candidate(3, grasp(M, T, H)), maneuver_name(M, Name).
wording(4, retract(M), Name) :- candidate(4, retract(M)), maneuver_name(M, Name).
wording(7, release(M, Mode), Name) :- candidate(7, release(M, Mode)), maneuver_name(M, Name), not hand_over_mode(Mode).
% A hand-over to a robot names both maneuvers: the giver's release, once the receiver's grasp
% holds (engine/answers.py words it "Open Fingers once Maddox's Bimanual Smash holds").
hand_over_mode(to_grasp(V)) :- candidate(7, release(_, to_grasp(V))).
wording(7, release(M, to_grasp(grasp(G, T, H))), hand_over(Name, Receiver, Taker)) :-
    candidate(7, release(M, to_grasp(grasp(G, T, H)))), maneuver_name(M, Name), maneuver_name(G, Taker),
    sc(_, _, _, R, _), desc_label(R, Receiver).
wording(8, retract(M), Name) :- candidate(8, retract(M)), maneuver_name(M, Name).
