% Social knowledge (sections 4.6.2 and 4.7): how a human receiver is approached.

%@ social(front_approach): Robots always approach humans from the front (section 4.6.2, footnote 5; section 4.7).
approach_allowed(R, front) :- receiver(R), human(R).
approach_allowed(R, any_direction) :- receiver(R), not human(R).

%@ social(no_approach_from_behind): An action that requires approaching a human from behind is invalid for the robot (Figure 4-5, lines 7-9).
invalid_navigation(M) :- obs_requires(M, approach_behind_human).

%@ social(handoff): Handing an object to a human: look toward the human's face while approaching; face seen means ready, else say "Here you go!" first; extend toward the human's hands, wait 2 s, open the fingers, retract (section 4.6.2).
handoff(1, "Look toward the human's face while approaching (its position from motion capture)") :- sc(_, _, _, R, _), human(R).
handoff(2, "Say \"Here you go!\" (no face detected: the human is not attentive)") :- sc(_, _, _, R, _), human(R), scope(human_attentive, no).
handoff(3, "Extend the hands toward the human's hands") :- sc(_, _, _, R, _), human(R).
handoff(4, "Wait 2 s for the human to take the object") :- sc(_, _, _, R, _), human(R).
handoff(5, "Open the fingers") :- sc(_, _, _, R, _), human(R).
handoff(6, "Retract the arms") :- sc(_, _, _, R, _), human(R).
