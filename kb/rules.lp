% Appendix F: the thesis's physics-based logical rules, over descriptor and geometry facts.
% Each rule that the reasoning uses carries its label (%@ rule(N): text) so that an
% explanation can name it and point here. Rules are phrased over configurations
% config(Object, Orientation, Support) (see vocabulary.lp). Affordances are derived as
%   affordance(Object, Affordance, Orientation, Support, Labels)
% where Labels is a tuple of the rules and criteria that derived it.

%@ rule(1): Liquids assume the shape of the container that houses them.
takes_container_shape(O) :- desc_property(O, is_liquid, true).

%@ rule(2): If an object has a cavity, it may be used as a container to hold other objects.
container(X) :- desc_property(X, has_cavity, true), desc_property(X, is_solid, true).
container(X) :- desc_receiving(X, cavity_depth, _).

%@ rule(3): If an object is not supported, it will fall downwards under the influence of gravity.
falls(O, Or, S) :- config(O, Or, S), unstable(O, Or, S).

%@ rule(4): A pendulum may experience oscillatory motion if it is supported by its pivot point.
affordance(O, swing_as_pendulum, Or, S, (rule(4), rule(5))) :-
    config(O, Or, S), hanging(S), flexible(O).

%@ rule(5): Objects attached by a flexible member are constrained to move in space by the motion limits of the member.
moves_within_member(O) :- flexible(O).

%@ rule(6): A translational force may cause a flat surface to slide on top of another flat surface if the force overcomes the static friction between the surfaces.
affordance(O, slide_when_pushed, Or, S, (rule(6),)) :-
    config(O, Or, S), surface(S), at_rest(O, Or, S), geom_rests_on_flat_face(O, Or),
    geom_contact_area(O, Or, S, A), param(min_slide_area, T), A >= T.
% What rule 6 is about is the static friction of a resting contact, not the flatness itself: a
% rigid body resting on a support polygon of facets or points (a shape with no face the mesh
% calls flat, a lump) that does not roll on it (rule 9's test) slides when pushed just as a flat
% face does. A round body that rolls (a ball, a cylinder on its side) is not one; nor is a
% flexible object, whose parts move within the member's limits when pushed (rule 5) rather than
% slide as one body.
affordance(O, slide_when_pushed, Or, S, (rule(6), rule(28))) :-
    config(O, Or, S), surface(S), at_rest(O, Or, S), not geom_rests_on_flat_face(O, Or), rigid(O),
    not geom_rolls(O, Or, S), geom_contact_area(O, Or, S, A), param(min_slide_area, T), A >= T.

%@ rule(7): An object has 6 degrees of freedom (translations and rotations about the x, y, and z axes) unless it is constrained by a support.
degrees_of_freedom(O, Or, S, 6) :- config(O, Or, S), falls(O, Or, S).

%@ rule(8): Humans usually prefer to grab objects by their handles, grips, or levers.
prefers_to_grab(H, O, P) :- human(H), desc_part_role(O, P, (handle; grip; lever)).

%@ rule(9): Round objects can roll if they are supported by a surface.
% Figure 4-7's observation narrows it: a tap rolls the object only when it rests on its round
% side (neutral equilibrium, geom_rolls); the same tap knocks an upright cylinder over.
affordance(O, roll_when_tapped, Or, S, (rule(9), observation(figure_4_7))) :-
    config(O, Or, S), surface(S), round_feature(O), at_rest(O, Or, S), geom_rolls(O, Or, S).

%@ rule(10): If the sum of forces and moments experienced by a body is equilibrium, the body will be at rest.
at_rest(O, Or, S) :- config(O, Or, S), surface(S), not unstable(O, Or, S).
at_rest(O, Or, S) :- config(O, Or, S), hanging(S).

%@ rule(11): An object A may fit into the cavity of object B if object A's volume is smaller than object B's volume.
% The receptacle's cavity is its opening times its depth; Constraint 2 (no rotation) adds that
% the object must pass the opening in the orientation it is carried in.
% (In thousandths of a cubic inch, computed to a hundredth of an inch to stay in range.)
cavity_volume(B, (W * D / 1000) / 10 * (H / 10) / 10) :- desc_receiving(B, cavity_opening, 1, W),
    desc_receiving(B, cavity_opening, 2, D), desc_receiving(B, cavity_depth, H).
opening(B, W, D) :- desc_receiving(B, cavity_opening, 1, W), desc_receiving(B, cavity_opening, 2, D).
passes_opening(O, Or, B) :- geom_dimensions(O, Or, X, Y, _), opening(B, W, D), X <= W, Y <= D.
passes_opening(O, Or, B) :- geom_dimensions(O, Or, X, Y, _), opening(B, W, D), X <= D, Y <= W.
affordance(O, fit_in(B), Or, S, (rule(11), constraint(2))) :-
    config(O, Or, S), container(B), cavity_volume(B, CV), geom_volume(O, V), V < CV, passes_opening(O, Or, B).

%@ rule(12): A body's center of mass is the average location of all the mass on that body.
% Computed from the meshes (engine/geometry.py); every stability fact rests on it.
center_of_mass_known(O) :- geom_volume(O, _).

%@ rule(14): Opposite magnetic poles attract each other.
attracts(O1, O2) :- desc_property(O1, magnetic, true), desc_property(O2, magnetic, true), O1 != O2.

%@ rule(15): Similar magnetic poles repel each other.
may_repel(O1, O2) :- attracts(O1, O2).

%@ rule(16): Many metals attract magnets.
attracts_magnets(O) :- desc_part_material(O, _, (steel; iron; metal)).

%@ rule(17): Humans cannot manipulate extremely hot objects with their bare hands.
too_hot_for_bare_hands(O) :- desc_property(O, temperature, T), param(hot_limit, L), T >= L.

%@ rule(18): Humans cannot manipulate extremely cold objects with their bare hands.
too_cold_for_bare_hands(O) :- desc_property(O, temperature, T), param(cold_limit, L), T <= L.

%@ rule(19): If the sum of forces and moments experienced by a body is not equilibrium, the body will move.
moves(O, Or, S) :- falls(O, Or, S).

%@ rule(20): Gases assume the shape of the container that houses them.
takes_container_shape(O) :- desc_property(O, is_gas, true).

%@ rule(21): Solids have a definite size and shape.
definite_shape(O) :- object(O), not desc_property(O, is_liquid, true), not desc_property(O, is_gas, true).

%@ rule(22): Solids do not assume the shape of the container that houses them.
keeps_shape_in_container(O) :- definite_shape(O), rigid(O).

%@ rule(23): A triangle has 3 sides and 3 corners.
corners(triangle, 3).
%@ rule(24): A square has 4 sides and 4 corners.
corners(square, 4).
%@ rule(25): A rectangle has 4 sides and 4 corners.
corners(rectangle, 4).

%@ rule(26): A cone may remain at rest if it is supported by a surface on its flat side.
%@ rule(27): A pyramid may remain at rest if it is supported by a surface on its flat side.
% Both are instances of rule 28 below, which the meshes decide for any shape.

%@ rule(28): A body is dynamically unstable if its center of gravity is not directly above the center of its support polygon with respect to the supporting surface.
% Measured on the mesh: the restoring lever arm of the centre of mass over the contact after a
% small tilt (geometry.tilt_degrees), in every horizontal direction, on the support's real top.
unstable(O, Or, S) :- config(O, Or, S), surface(S), geom_stability_margin(O, Or, S, M),
    param(stability_tolerance, T), M < -T.

%@ rule(29): A body that does not have a round feature will not roll about an axis attached to itself if it experienced by a force on a surface.
cannot_roll(O) :- object(O), not round_feature(O).

%@ rule(30): A body may rotate about a pivot point on the supporting surface if it is experienced by a force that causes a positive moment with respect to its mass center.
% Figure 4-7: a tap tips an upright cylinder over; it tips objects whose tipping angle (from the
% mesh) is small.
affordance(O, topple_when_tapped, Or, S, (rule(30), rule(28), observation(figure_4_7))) :-
    config(O, Or, S), surface(S), at_rest(O, Or, S), geom_tipping_angle(O, Or, S, A),
    param(topple_degrees, T), A < T.

%@ rule(31): Many metals conduct electricity.
conducts(O) :- desc_part_material(O, _, (steel; iron; copper; aluminium; metal)).
conducts(O) :- desc_property(O, conductive, true).

%@ rule(32): Foam is a deformable material.
deformable(O, P) :- foam(O, P).
affordance(O, squeeze, Or, S, (rule(32),)) :- config(O, Or, S), foam(O, _).

% --- affordances of delivery (section 4.9.3), over the receivers' descriptors -------------

%@ criterion(xylo_lay_across): An object can be laid across Xylo's arms if its largest horizontal dimension L is at least the arm gap plus a 1 in margin (section 4.9.3, Figure 4-18a-b).
affordance(O, lay_across(R), Or, S, (criterion(xylo_lay_across), rule(3))) :-
    config(O, Or, S), desc_receiving(R, arm_gap, G), param(xylo_lay_margin, M),
    geom_body_largest_horizontal_dimension(O, Or, L), L >= G + M.

%@ criterion(xylo_ring): An object with a ring feature can be looped over an end effector, whatever its L (section 4.9.3, Figure 4-18c).
affordance(O, loop_over(R), Or, S, (criterion(xylo_ring), rule(5))) :-
    config(O, Or, S), ring_feature(O, P), geom_ring(O, P, Inner, _, _),
    desc_receiving(R, rod_diameter, D), Inner > D.

% --- the short forms ---------------------------------------------------------------------
affords(O, A, Or, S) :- affordance(O, A, Or, S, _).
affords(O, A)        :- affords(O, A, _, _).
