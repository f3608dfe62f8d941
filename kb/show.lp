% What the engine reads back from large answer sets (engine/answers.py): the scene catalogue,
% a scene's analysis (only without the generator) and, with it, each strategy's steps. The
% engine reads every atom of small answer sets (queries, affordances, the repertoire).

#show raw_scene/2.  #show catalogue/2.  #show drop/4.  #show set_factor/2.
#show plan_step/3.
#show clash/2.
#show planning_scene(O, Or, S, R, A) : planning_scene(O, Or, S, R, A), not generating.
#show option(N, V) : option(N, V), not generating.
#show variant_of(N, V, C) : variant_of(N, V, C), not generating.
#show rejected(N, V, L, D) : rejected(N, V, L, D), not generating.
#show impossible_at(N) : impossible_at(N), not generating.
#show wording(N, V, T) : wording(N, V, T), not generating.
#show handoff(N, T) : handoff(N, T), not generating.
#show rank_key/3.
#show tie_key/3.
