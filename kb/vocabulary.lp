% The shared vocabulary: input predicates, the world's entities and the classes every other
% program uses. Input facts come from engine/facts.py: desc_ (descriptors), geom_ (meshes),
% obs_ (observations), param (parameters.yaml), scope (a query's scene). Measures are
% integers in thousandths (of an inch, a square inch, a cubic inch or a degree).

#defined desc_part_role/3.     #defined desc_part_flexible/2.   #defined desc_part_material/3.
#defined desc_same_orientation/3. #defined desc_same_approach/3. #defined desc_hybrid_of/2.
#defined desc_property/3.      #defined desc_tactile/2.         #defined desc_palm_opens_flat/1.
#defined desc_palm_area/2.     #defined desc_receiving/3.       #defined desc_receiving/4.
#defined desc_reach/3.         #defined desc_support_size_class/2. #defined desc_hold_height/2.
#defined desc_catalogue_order/2. #defined desc_mobile/1.        #defined desc_has_face/1.
#defined geom_ring/5.          #defined geom_round/2.           #defined geom_flat_face/4.
#defined geom_single_shape/2.  #defined geom_footprint_symmetric/2. #defined geom_flexible_member_vertical/2.
#defined geom_rolls/3.         #defined geom_stability_margin/4. #defined geom_tipping_angle/4.
#defined geom_contact_area/4.  #defined geom_support_top/3.     #defined geom_rest_height/4.
#defined geom_rests_on_flat_face/2. #defined geom_press_offset/4. #defined desc_palm_width/2. #defined obs_direction/2. #defined obs_grasp_style/2.
#defined geom_part_at_top/3. #defined geom_part_at_bottom/3. #defined geom_part_above_center_of_mass/3. #defined geom_part_over_com_after_turn/5. #defined geom_part_side/4. #defined geom_mirror_parts/3.
#defined obs_hands/2.          #defined obs_requires/2.         #defined obs_robot_maneuver/2.
#defined obs_alternative/2.

% --- the world ---------------------------------------------------------------------------
object(O)      :- desc_object(O).
agent(A)       :- desc_agent(A).
support(S)     :- desc_support(S).
manipulator(A) :- desc_role(A, manipulator).
receiver(A)    :- desc_role(A, receiver).
human(A)       :- desc_agent_type(A, human).
receptacle(A)  :- desc_agent_type(A, receptacle).

% Orientations of Table 2.1 (and any an object's descriptor adds), approach directions of
% Appendix B.
orientation(Or) :- geom_orientation(_, Or).
approach(front; side).

hanging(S) :- desc_support_type(S, hanging).
surface(S) :- desc_support_type(S, surface).

% --- object classes (Table 3.2), from descriptors and geometry ---------------------------
flexible(O) :- desc_part_flexible(O, _).
rigid(O)    :- object(O), not flexible(O).
handle(O, P) :- desc_part_role(O, P, handle).
has_handles(O) :- handle(O, _).
handle_count(O, N) :- object(O), N = #count { P : handle(O, P) }.
% A ring feature is a part with a through hole (genus >= 1 of its mesh).
ring_feature(O, P) :- geom_ring(O, P, _, _, _).
round_feature(O)   :- geom_round(O, _).
foam(O, P) :- desc_part_material(O, P, foam).

% "is a sphere", "is a 2D polygon" of Table 3.2, from the meshes.
is_shape(O, sphere)     :- geom_single_shape(O, sphere).
is_shape(O, box)        :- geom_single_shape(O, box), not is_shape(O, polygon_2d).
is_shape(O, cylinder)   :- geom_single_shape(O, cylinder).
is_shape(O, polygon_2d) :- geom_single_shape(O, box), geom_thickness_ratio(O, R),
                           param(thin_ratio, T), R <= T.
has_shape_feature(O, Shape) :- desc_part_shape(O, _, Shape).

% A surface support with a small top is a pedestal (the post of Figure 2-8c).
pedestal(S) :- surface(S), geom_support_top(S, _, Area), param(narrow_top_area, T), Area < T.

% --- the configurations a query considers -------------------------------------------------
% Every object in every orientation on every support, unless `scope` narrows it to a scene.
% The engine gives scope(object, O) and scope(manipulator, A) as facts (a control per object
% and manipulator); the rest of a scene is external atoms, switched between solves, so one
% grounding serves every scene of an object.
#defined scope/2.
#external scope(orientation, Or) : geom_orientation(_, Or).
#external scope(support, S) : desc_support(S).
#external scope(receiver, R) : desc_role(R, receiver).
#external scope(human_attentive, (yes; no)).
scoped(K) :- scope(K, _).
in_scope(object, O)      :- object(O), not scoped(object).
in_scope(object, O)      :- scope(object, O).
in_scope(orientation, X) :- orientation(X), not scoped(orientation).
in_scope(orientation, X) :- scope(orientation, X).
in_scope(support, S)     :- support(S), not scoped(support).
in_scope(support, S)     :- scope(support, S).
config(O, Or, S) :- in_scope(object, O), in_scope(orientation, Or), in_scope(support, S),
                    geom_orientation(O, Or).
