% Conventions of the scene catalogue that the thesis implies but does not state. Each is a
% labelled rule over object features and support geometry; docs/decisions.md gives the
% passages and the reasoning.

%@ convention(hanging_support_size): The hanging support for large objects takes objects whose largest dimension is at least large_object_dimension; the one for small objects takes the rest (captions of Figure 2-8a-b; each object hangs from one of them in Appendices A and E).
suits(S, O) :- hanging(S), desc_support_size_class(S, large), object(O),
    geom_largest_dimension(O, D), param(large_object_dimension, T), D >= T.
suits(S, O) :- hanging(S), desc_support_size_class(S, small), object(O),
    geom_largest_dimension(O, D), param(large_object_dimension, T), D < T.
excluded_config(O, Or, S, convention(hanging_support_size), (largest_dimension(D), size_class(C))) :-
    config(O, Or, S), hanging(S), not suits(S, O), geom_largest_dimension(O, D), desc_support_size_class(S, C).

%@ convention(pedestal_holds_balls_and_plates): A pedestal (a surface support with a narrow top, the post) holds rigid balls, which sit on its top, and rigid 2D polygons (plates), which lie across it; no other shape is placed on it (Appendix A puts only the flat plate and the foam ball on the post; Appendix E puts nothing on it).
pedestal_shape(O) :- rigid(O), is_shape(O, sphere).
pedestal_shape(O) :- rigid(O), is_shape(O, polygon_2d).
excluded_config(O, Or, S, convention(pedestal_holds_balls_and_plates), (not_ball_or_plate,)) :-
    config(O, Or, S), pedestal(S), not pedestal_shape(O).

%@ convention(flexible_stands_only_when_hung): A flexible member cannot bear its own weight standing up: an object whose flexible member would be vertical stands only when it hangs (section 5.2, Figure 5-2; rules 3 and 5).
excluded_config(O, Or, S, convention(flexible_stands_only_when_hung), (rule(5), rule(3), flexible_member_vertical)) :-
    config(O, Or, S), flexible(O), geom_flexible_member_vertical(O, Or), not hanging(S).

%@ convention(symmetric_plan): An object whose plan view is unchanged by a quarter turn about the vertical looks the same from the front and from the side, so only the front approach is kept (Appendix A trains the upright cylinder from the front only).
same_approach(O, Or, side, front, convention(symmetric_plan)) :- geom_footprint_symmetric(O, Or).
