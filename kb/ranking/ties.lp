% Ties left after the learned success S (section 4.10.3). The thesis draws between equal
% strategies at random and says a tie at rank 1 never happened to it; its networks had trials
% we do not have (for delivery, for the box with handles). Where S cannot tell two strategies
% apart, these stated physical criteria do, in priority order, before any random draw:
%
%   tie_key(Priority, Value, Label)   in each strategy's answer set: a lower Value ranks
%                                      first; applied after S, by Priority, 1 first
%
% docs/ranking.md shows which scenes' rank 1 each decides.

%@ tie(more_contact): Two hands pressing two faces of an object hold it by more contact than two hands pressing one member or its top (Figure 4-20: two hands with more contact between the hands and the faces hold, S = 2; with few contact points the object slips or turns, S = 1).
presses_two_faces :- chosen(3, grasp(_, lateral(_), 2)).
tie_key(1, 0, tie(more_contact)) :- presses_two_faces.
tie_key(1, 1, tie(more_contact)) :- chosen(3, grasp(_, _, 2)), not presses_two_faces.
rank_value_text(tie(more_contact), 0, "two hands press two faces (more contact, Figure 4-20)").
rank_value_text(tie(more_contact), 1, "two hands press one member or the top (less contact, Figure 4-20)").

%@ tie(front_approach): Nexi approaches an object so that her body is directly in front of it (section 4.9.1): the front is the default approach; "any direction" names the same motion where the direction does not matter, and the side is taken only where a key asks for it (Scenario C, Constraint 5).
tie_key(2, 0, tie(front_approach)) :- chosen(1, approach(front)).
tie_key(2, 1, tie(front_approach)) :- chosen(1, approach(any)).
tie_key(2, 2, tie(front_approach)) :- chosen(1, approach(side)).
rank_value_text(tie(front_approach), 0, "the object approached from the front (section 4.9.1)").
rank_value_text(tie(front_approach), 1, "the object approached from any direction").
rank_value_text(tie(front_approach), 2, "the object approached from the side").

%@ tie(forward_extension): The hands extend forward to the object unless a key asks for more: forward is the reach Tables 4.1 and 6.1-6.3 print (only Table 6.4, whose strategy is impossible, reaches upward to a hung object).
tie_key(3, 0, tie(forward_extension)) :- chosen(2, extend(forward, _)).
tie_key(3, 1, tie(forward_extension)) :- chosen(2, extend(D, _)), D != forward.
rank_value_text(tie(forward_extension), 0, "the hands extend forward to the object").
rank_value_text(tie(forward_extension), 1, "the hands reach upward to the object").

%@ tie(delivery_extension): For delivery the hands extend upwards when the object must rise to the receiver: a receiver that takes it from below (a human's hands, Xylo's arms it is laid across), or a receptacle whose rim is above the object's bottom after step 4; and outwards when the object is already above the rim, or its ring slides along an end effector that points at the robot (Tables 4.1, 6.1-6.4).
bottom_after_retraction(B + L) :- sc(O, Or, S, _, _), object_span(O, Or, S, B, _), param(retract_lift, L),
    chosen(4, retract(M)), obs_direction(M, upward).
bottom_after_retraction(B - L) :- sc(O, Or, S, _, _), object_span(O, Or, S, B, _), param(retract_lift, L),
    chosen(4, retract(M)), obs_direction(M, downward).
rises_to_receiver :- chosen(7, release(_, (into_hands; onto_arms))).
rises_to_receiver :- chosen(7, release(_, into_receptacle)), sc(_, _, _, R, _), desc_height(R, Rim),
    bottom_after_retraction(B), B < Rim.
delivery_direction(upward) :- rises_to_receiver.
delivery_direction(outward) :- chosen(7, _), not rises_to_receiver.
tie_key(4, 0, tie(delivery_extension)) :- chosen(6, extend(D, _)), delivery_direction(D).
tie_key(4, 1, tie(delivery_extension)) :- chosen(6, extend(D, _)), not delivery_direction(D).
rank_value_text(tie(delivery_extension), 0, "the delivery extension goes the way the object must: up to a receiver that takes it from below or over a rim above it, out otherwise").
rank_value_text(tie(delivery_extension), 1, "the delivery extension goes up where the object need not rise, or out where it must").
