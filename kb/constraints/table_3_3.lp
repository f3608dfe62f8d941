% Table 3.3: the constraints imposed on the reasoning system. Each is labelled
% (%@ constraint(N): text). They do not forbid directly: they derive what is excluded, with
% the facts that triggered it, so explanations can show why (the strategy layer turns
% exclusions of a strategy into integrity constraints).

%@ constraint(1): The manipulator agent may translate an object in any direction before, during, or after manipulation.
may_translate(A, O) :- manipulator(A), object(O).

%@ constraint(2): The manipulator agent may not rotate an object around any axis located on the object's body before, during, or after manipulation.
% So no regrasp and no reorientation: an object is delivered in the orientation it was found in.
% The thesis imposes it because Nexi cannot sense the forces in her hands (section 7.2.2); a
% manipulator with tactile sensing in its hands is not bound by it (kb/strategies/regrasp.lp).
may_not_rotate(A, O) :- manipulator(A), object(O), not regrasps(A).
excluded_maneuver(A, M, constraint(2), requires(regrasp)) :- manipulator(A), obs_requires(M, regrasp), not regrasps(A).

%@ constraint(3): The manipulator agent may not touch the supporting structures in the environment to aid in object manipulation.
may_not_touch(A, S) :- manipulator(A), support(S).

%@ constraint(4): Any object configurations that cause dynamic instability between object and support are not considered.
excluded_config(O, Or, S, constraint(4), (rule(28), stability_margin(M))) :-
    unstable(O, Or, S), geom_stability_margin(O, Or, S, M).

%@ constraint(5): Any object with at least one handle must be manipulated such that at the time of object delivery to a human receiver agent, at least one handle is available for the receiver agent to grab.
handle_must_stay_free(O, R) :- object(O), has_handles(O), human(R).
