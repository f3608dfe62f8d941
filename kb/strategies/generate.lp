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

% The clashes (cross-step criteria) are in kb/constraints/strategy.lp.
:- clash(_, _), not allow_clashes.
% When no strategy can use a lifted value cleanly, the simulation check executes the strategies
% with the fewest clashes: each distinct clash costs one. Only solves that ask for optimal
% models weigh it (the engine's controls ignore weak constraints otherwise).
:~ clash(Label, Detail), allow_clashes. [1@1, Label, Detail]

% Output of a plan: the chosen value and its wording for every step.
plan_step(N, V, Text) :- chosen(N, V), wording(N, V, Text).
