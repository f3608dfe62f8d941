% Strategies that differ only by a symmetry the knowledge base knows are one strategy with its
% variants (engine/strategies.py groups them; `manip plan --json` lists them as `variants`).
%
%   variant_of(Step, Value, Canonical)   Value of Step is the same to execute as Canonical
%
% The canonical value is the one whose wording the thesis's tables use.

%@ symmetry(mirror_parts): Two parts that are mirror images through the object's centre of mass are the same to hold: taking the second is a variant of taking the first (the left or the right of two identical handles).
variant_of(3, grasp(M, part(Q), H), grasp(M, part(P), H)) :-
    candidate(3, grasp(M, part(Q), H)), sc(O, _, _, _, _), geom_mirror_parts(O, P, Q).

% A regrasp that brings the mirror image of a handle on top (and frees the mirror of the other)
% is the same to execute (kb/strategies/regrasp.lp).
variant_of(3, grasp(M, turn(Q, P), H), grasp(M, turn(P, Q), H)) :-
    candidate(3, grasp(M, turn(Q, P), H)), sc(O, _, _, _, _), geom_mirror_parts(O, P, Q).
