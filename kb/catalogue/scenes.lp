% The scene catalogue (section 5.2): the raw combinations of a scene set, and every reason a
% combination is dropped. A scene set's raw product combines the set's objects with every
% orientation and support and either every receiver (the experiment, Table 5.1) or every
% navigation approach (training, Appendix A).

scene_set(Set) :- desc_object_set(_, Set).
set_object(Set, O) :- desc_object_set(O, Set).
set_factor(training, approach).
set_factor(Set, receiver) :- scene_set(Set), not set_factor(Set, approach).

%@ convention(experiment_receivers): The experiment's receivers are section 2.5's receiving agents; a robot that takes an object with its own grasp (section 7.3.2's robots as receivers) is planned for when asked (--receiver), not counted in the catalogue (Table 5.1's counts multiply by the three receivers).
experiment_receiver(R) :- receiver(R), not desc_receiving(R, own_grasp, true).
raw_scene(Set, scene(O, Or, S, R)) :- set_factor(Set, receiver), set_object(Set, O), config(O, Or, S), experiment_receiver(R).
raw_scene(Set, scene(O, Or, S, A)) :- set_factor(Set, approach), set_object(Set, O), config(O, Or, S), approach(A).

%@ appendix_b(orientation): Orientations that Appendix B marks "same as" another orientation of the object are not counted apart (section 5.2, Figure 5-2).
excluded_config(O, Or, S, appendix_b(orientation), (same_as(Same),)) :-
    config(O, Or, S), desc_same_orientation(O, Or, Same).

%@ appendix_b(approach): Navigation approaches that Appendix B marks "same as" another approach to the object are not counted apart.
same_approach(O, Or, A, Same, appendix_b(approach)) :- config(O, Or, _), desc_same_approach(O, A, Same).

% Why a raw scene is dropped: its configuration is excluded, or (training) its approach is
% the same as another one.
% (The scene is written out as scene(O, Or, S, F), not matched with `=`, so that the grounder
% can join raw scenes and exclusions on O, Or and S instead of pairing every two of them.)
drop(Set, scene(O, Or, S, F), Label, Detail) :- raw_scene(Set, scene(O, Or, S, F)),
    excluded_config(O, Or, S, Label, Detail).
drop(Set, scene(O, Or, S, A), Label, (same_as(Same),)) :- raw_scene(Set, scene(O, Or, S, A)),
    set_factor(Set, approach), same_approach(O, Or, A, Same, Label).
dropped(Set, Scene) :- drop(Set, Scene, _, _).

catalogue(Set, Scene) :- raw_scene(Set, Scene), not dropped(Set, Scene).
