% A social rule pack (section 7.4.1): in Japan, objects viewed as gifts are given and received
% with both hands, a sign of respect that trumps the logic of using one hand for a light object.
% Packs are not loaded by default: `manip plan --pack japan_gifts ...` (or --rules this file).

% In the Santa's Workshop task every object handed over is a toy for the children: a gift.
gift(O) :- object(O).
gift(O) :- desc_property(O, is_gift, true).

%@ social(japan_gift_two_hands): In Japan a gift is handed to a person with both hands (section 7.4.1, Figure 7-2).
rejected(N, V, social(japan_gift_two_hands), (gift(O), receiver(R))) :-
    candidate(N, V), N = (2; 6), V = extend(_, 1), sc(O, _, _, R, _), human(R), gift(O).
rejected(3, grasp(M, T, 1), social(japan_gift_two_hands), (gift(O), receiver(R))) :-
    candidate(3, grasp(M, T, 1)), sc(O, _, _, R, _), human(R), gift(O).
