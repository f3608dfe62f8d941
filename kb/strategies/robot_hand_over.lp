% Robots as receivers (section 7.3.2): a robot whose descriptor says it takes an object with its
% own grasp (receiving.own_grasp) is handed the object hand to hand. The giver brings the object
% to it (steps 5-6); at step 7 the receiver grasps it with a maneuver of its own repertoire, and
% the giver opens its fingers only once that grasp holds. So step 7's value names the receiver's
% grasp: release(open_fingers, to_grasp(Grasp)), Grasp one of the receiver's grasp forms
% (kb/strategies/steps.lp), judged by the same criteria as the giver's own grasps where they do
% not need the support (grasp_unfit/4, kb/constraints/strategy.lp), and by what the giver's hands
% leave free. Both robots are manipulators, so Constraint 2 binds both: neither may regrasp or
% turn the object (their repertoires have no such maneuver, kb/repertoire/filter.lp).

robot_receiver(R) :- receiver(R), desc_receiving(R, own_grasp, true).
grasping_agent(R) :- sc(_, _, _, R, _), robot_receiver(R).

candidate(7, release(open_fingers, to_grasp(V))) :- sc(_, _, _, R, A), robot_receiver(R),
    release_maneuver(A, open_fingers), grasp_form(R, V).

rejected(7, release(M, to_grasp(V)), Label, Detail) :- candidate(7, release(M, to_grasp(V))), sc(_, _, _, R, _),
    grasp_unfit(R, V, Label, Detail).

%@ criterion(receiver_is_the_giver): A manipulator does not hand an object to itself.
rejected(7, release(M, to_grasp(V)), criterion(receiver_is_the_giver), (agent(R),)) :-
    candidate(7, release(M, to_grasp(V))), sc(_, _, _, R, R).

%@ criterion(hand_over_in_the_air): At a hand-over the giver holds the object up, clear of every support: a grasp that slides the object across a surface first (push and collect, rule 6) has none to slide it on.
rejected(7, release(M, to_grasp(grasp(G, ends, H))), criterion(hand_over_in_the_air), (rule(6),)) :-
    candidate(7, release(M, to_grasp(grasp(G, ends, H)))).

%@ criterion(hand_over_free_faces): At a hand-over the two robots face each other, so the receiver's hands come to the object from the same sides as the giver's: the receiver's grasp must take what the giver's leaves free — not the faces the giver presses (its palms come in from those sides for a scoop too), not the top it presses, not a part its hands hold or cover (a scoop's palms carry the parts at the object's bottom, and its flexible members, which cannot hold themselves up: rule 3), not from under palms that carry it.
holds_from(grasp(M, lateral(X), H), sides) :- grasp_form(_, grasp(M, lateral(X), H)).
holds_from(grasp(M, ends, H), sides)       :- grasp_form(_, grasp(M, ends, H)).
holds_from(grasp(M, under, H), sides)      :- grasp_form(_, grasp(M, under, H)).
holds_from(grasp(M, under, H), under)      :- grasp_form(_, grasp(M, under, H)).
holds_from(grasp(M, top, H), sides)        :- grasp_form(_, grasp(M, top, H)).   % the same faces, at their top edge (Figure 4-20b)
holds_from(grasp(M, part(P), H), part(P))  :- grasp_form(_, grasp(M, part(P), H)).
holds_from(grasp(M, T, H), part(P))        :- candidate(3, grasp(M, T, H)), covers(grasp(M, T, H), P).
holds_from(grasp(M, under, H), part(P))    :- grasp_form(_, grasp(M, under, H)), sc(O, Or, _, _, _), geom_part_at_bottom(O, Or, P).   % on the palms
holds_from(grasp(M, under, H), part(P))    :- grasp_form(_, grasp(M, under, H)), sc(O, _, _, _, _), desc_part_flexible(O, P).      % lies on them (rule 3)
clash(criterion(hand_over_free_faces), (giver(Giver), receiver(Taker), both(Where))) :-
    chosen(3, Giver), chosen(7, release(_, to_grasp(Taker))), holds_from(Giver, Where), holds_from(Taker, Where).

%@ criterion(hand_over_near_part): Face to face with the giver, the receiving robot reaches the parts on its own side of the object or between, not one on the giver's side, behind the object by the giver's body. The giver stands where it approached the object: in front of it (the descriptor's -y side) from the front; from the side, at the side of the part it grasps, else at the +x side (where the simulation's side approach stands, sim_check/simulate.py setting).
giver_stands(neg_y) :- chosen(1, approach(front)).
giver_stands(neg_x) :- chosen(1, approach(side)), chosen(3, grasp(_, part(P), _)), sc(O, Or, _, _, _), geom_part_side(O, Or, P, neg_x).
giver_stands(pos_x) :- chosen(1, approach(side)), not giver_stands(neg_x).
clash(criterion(hand_over_near_part), (part(P), giver_side(Side))) :-
    chosen(7, release(_, to_grasp(grasp(_, part(P), _)))), giver_stands(Side), sc(O, Or, _, _, _),
    geom_part_side(O, Or, P, Side).
