% =============================================================================
% preference.lp -- the prioritized circumscription policy (SPEC section 2):
% fewest places first (priority 2), then fewest paths (priority 1), paths
% counted as A4 classes, untravelled fragments included (topology.lp).
% =============================================================================

#minimize { 1@2,T,place : new_place(T), step(T) }.
#minimize { F@1,T,fragments : fragments(T,F), step(T) ;
           -1@1,T,segment : new_segment(T), step(T) }.
