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

%@ ranking(xylo_hookable): Xylo takes an object by looping its ring over the end effector, so what matters is how the ring is held (section 4.10.3: the capabilities of receiver agents): a ring one hand holds, part of it free, is guided onto the end effector; a ring left wholly free while the hands hold elsewhere swings as a pendulum (Table 4.3: c before a); a ring with no part left free, as both hands at the handle leave it (Table 4.3, d), gives the end effector nothing to pass through.
hooked(V, P) :- chosen(7, release(hang, onto_end_effector)), chosen(3, V), sc(O, Or, _, _, _), hang_ring(O, Or, P).
hook_ease(0) :- hooked(V, P), covers(V, P), part_left_free(V, P).
hook_ease(1) :- hooked(V, P), not covers(V, P).
hook_ease(2) :- hooked(V, P), not part_left_free(V, P).
% An object with more than one ring to hang by is hooked by its best-held one.
rank_key(2, E, ranking(xylo_hookable)) :- hook_ease(E), not hook_ease(F) : hook_ease(F), F < E.
rank_value_text(ranking(xylo_hookable), 0, "the ring is guided onto the end effector by the hand holding it").
rank_value_text(ranking(xylo_hookable), 1, "the ring, left wholly free, swings as a pendulum while it is hooked").
rank_value_text(ranking(xylo_hookable), 2, "no part of the ring it is hooked by is left free").

% --- the robot's ease --------------------------------------------------------------------------
%@ ranking(least_arm_use): Maneuvers that use one arm rank before those that need both (section 4.10.3).
rank_key(3, H, ranking(least_arm_use)) :- step_hands(3, H).
rank_value_text(ranking(least_arm_use), 1, "one hand").
rank_value_text(ranking(least_arm_use), 2, "both hands").
