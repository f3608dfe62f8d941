% Social knowledge (sections 4.6.2 and 4.7): how a human receiver is approached.

%@ social(front_approach): Robots always approach humans from the front (section 4.6.2, footnote 5; section 4.7).
approach_allowed(R, front) :- receiver(R), human(R).
approach_allowed(R, any_direction) :- receiver(R), not human(R).

%@ social(no_approach_from_behind): An action that requires approaching a human from behind is invalid for the robot (Figure 4-5, lines 7-9).
invalid_navigation(M) :- obs_requires(M, approach_behind_human).
