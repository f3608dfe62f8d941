% Obstacles (thesis 7.3.1; section 4.7): an approach is possible only where Nexi can stand at the
% approach distance and reach the target with nothing in between. engine/navigation.py computes,
% from the room's geometry (its receivers, the scene's support, the boxes in its way), which
% approaches have no such place: approach_blocked(Target, Support, Approach, Blocker), Target
% `object` (standing at the support's place) or a receiver.

#defined approach_blocked/4.

%@ criterion(approach_blocked): Nexi approaches the object or the receiver only from a side where it can stand at the approach distance, inside the walls and clear of every obstacle, with nothing across the way from there to the target (thesis 7.3.1, obstacles around objects and agents; section 4.7).
rejected(1, approach(D), criterion(approach_blocked), (blocked_by(B),)) :-
    candidate(1, approach(D)), sc(_, _, S, _, _), approach_blocked(object, S, D, B).
rejected(5, approach(D), criterion(approach_blocked), (blocked_by(B),)) :-
    candidate(5, approach(D)), sc(_, _, S, R, _), approach_blocked(R, S, D, B).
