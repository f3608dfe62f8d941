% The scene factors the Bayesian networks condition on (section 4.5: "the physics-, social-
% and capability-based factors present in the manipulation environment"), derived for the
% configuration in scope: bn_factor(Name, Value). bn_domain(Name, Value) lists every value a
% factor can take, so the networks have a state for combinations no trial has seen yet.

bn_object(O) :- scope(object, O).
bn_config(O, Or, S) :- config(O, Or, S), bn_object(O), scope(orientation, Or), scope(support, S).

named_shape(O) :- is_shape(O, (sphere; box; polygon_2d; cylinder)).
bn_factor(shape, Shape) :- bn_config(O, _, _), is_shape(O, Shape), named_shape(O).
bn_factor(shape, other) :- bn_config(O, _, _), not named_shape(O).
bn_factor(round, yes) :- bn_config(O, _, _), round_feature(O).
bn_factor(round, no)  :- bn_config(O, _, _), not round_feature(O).
bn_factor(handles, yes) :- bn_config(O, _, _), has_handles(O).
bn_factor(handles, no)  :- bn_config(O, _, _), not has_handles(O).
bn_factor(flexible, yes) :- bn_config(O, _, _), flexible(O).
bn_factor(flexible, no)  :- bn_config(O, _, _), rigid(O).
bn_factor(orientation, Or) :- bn_config(_, Or, _).
% Standing (taller than it is long and wide) or lying, from the geometry: what the approach and
% the reach to the object meet, whatever the orientation is called (the experiment's upside-down
% half cylinder lies as the flat one does; no training object is upside down).
bn_factor(posture, standing) :- bn_config(O, Or, _), geom_dimensions(O, Or, X, Y, Z), Z > X, Z > Y.
bn_factor(posture, lying) :- bn_config(O, Or, _), not bn_factor(posture, standing).
support_kind(S, hanging)  :- hanging(S).
support_kind(S, pedestal) :- pedestal(S).
support_kind(S, surface)  :- surface(S), not pedestal(S).
bn_factor(support, K) :- bn_config(_, _, S), support_kind(S, K).
bn_factor(receiver, T) :- bn_config(_, _, _), scope(receiver, R), desc_agent_type(R, T).
bn_factor(receiver, none) :- bn_config(_, _, _), not scoped(receiver).

bn_domain(shape, (sphere; box; polygon_2d; cylinder; other)).
bn_domain((round; handles; flexible), (yes; no)).
bn_domain(orientation, Or) :- orientation(Or).
bn_domain(posture, (standing; lying)).
bn_domain(support, (hanging; pedestal; surface)).
bn_domain(receiver, (robot; human; receptacle; none)).

% What a grasp holds, by kind, so trials on one object inform grasps of another (section 2.3:
% the experiment objects are hybrids of the training ones): bn_target(Target, Kind) for the
% grasp targets of kb/strategies/steps.lp.
bn_target(lateral(X), lateral) :- bn_object(_), object_approach(X).
bn_target(top, top) :- bn_object(_).
bn_target(ends, ends) :- bn_object(_).
bn_target(part(P), flexible_member) :- bn_object(O), desc_part_flexible(O, P).
bn_target(part(P), ring) :- bn_object(O), geom_ring(O, P, _, _, _), not desc_part_flexible(O, P).
bn_target(part(P), compact_part) :- bn_object(O), desc_part(O, P), not thin_member(O, P).
bn_domain(target, (lateral; top; ends; flexible_member; ring; compact_part)).
