% Ranking strategies (section 4.10.3): the preferences that order a scene's feasible
% strategies, most important first. Constraint 5 trumps them all: it has already removed the
% strategies that leave a human no handle (kb/constraints/strategy.lp).
%
%   rank_key(Priority, Value, Label)   in each strategy's answer set: a lower Value ranks
%                                      first; keys compare by Priority, 1 first
%   rank_value_text(Label, Value, Text) what a key's value means, for the reasons printed
%
% The engine (engine/ranking.py) puts before these keys the failures recorded for the
% strategy in this scene (section 4.10.4: a failed strategy is unfit for the scene; the
% parameter unfit_after_failures says how many) and after them the networks' probability of
% success (the success rate S); ties left after that are broken by a seeded random draw.

% --- the receiver's capabilities (Table 4.3) -------------------------------------------------
%@ ranking(human_handle_free): A human receiver prefers the whole of a handle left free to only part of one (Table 4.3: the ring on rope held at the rope ranks above held at the ring).
whole_handle_free :- chosen(3, V), sc(O, _, _, R, _), human(R), grasp_handle(O, P), not covers(V, P).
rank_key(1, 0, ranking(human_handle_free)) :- whole_handle_free.
rank_key(1, 1, ranking(human_handle_free)) :- chosen(3, _), sc(O, _, _, R, _), human(R), grasp_handle(O, _),
    not whole_handle_free.
rank_value_text(ranking(human_handle_free), 0, "a whole handle stays free for the human").
rank_value_text(ranking(human_handle_free), 1, "only part of a handle stays free for the human").

%@ ranking(xylo_hookable): Hung on Xylo's end effector, a ring held by one hand is easy to hook; a ring left free while the hands hold elsewhere swings as a pendulum (rule 4); a ring covered by both hands is hard to hook (Table 4.3).
hooked(V) :- chosen(7, release(hang, onto_end_effector)), chosen(3, V).
hook_ease(0) :- hooked(grasp(_, part(P), 1)), sc(O, Or, _, _, _), hang_ring(O, Or, P).
hook_ease(2) :- hooked(grasp(_, part(P), 2)), sc(O, Or, _, _, _), hang_ring(O, Or, P).
hook_ease(1) :- hooked(_), not hook_ease(0), not hook_ease(2).
rank_key(2, E, ranking(xylo_hookable)) :- hook_ease(E).
rank_value_text(ranking(xylo_hookable), 0, "the ring is guided onto the end effector by the hand holding it").
rank_value_text(ranking(xylo_hookable), 1, "the free ring swings as a pendulum while it is hooked").
rank_value_text(ranking(xylo_hookable), 2, "both hands cover the ring it is hooked by").

% --- the robot's ease --------------------------------------------------------------------------
%@ ranking(least_arm_use): Maneuvers that use one arm rank before those that need both (section 4.10.3).
rank_key(3, H, ranking(least_arm_use)) :- step_hands(3, H).
rank_value_text(ranking(least_arm_use), 1, "one hand").
rank_value_text(ranking(least_arm_use), 2, "both hands").
