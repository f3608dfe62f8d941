% A training scene (section 4.10, Appendix A): an object, its orientation and support, and the
% direction the robot approaches it from; there is no receiver. Given as scope(approach, X)
% with the object, orientation and support, it is planned like a delivery scene up to the
% grasp and the retraction (kb/strategies/steps.lp), with `none` in the receiver's place.

#external scope(approach, (front; side)).

training_scene(O, Or, S, A) :- scope(approach, _), scope(object, O), scope(orientation, Or), scope(support, S),
    not scoped(receiver), plan_manipulator(A), config(O, Or, S), manipulator(A).
sc(O, Or, S, none, A) :- training_scene(O, Or, S, A).
