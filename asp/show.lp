% =============================================================================
% show.lp -- shown atoms (SPEC section 4).  place/2 and rotation/2 are the
% map; segment/4 and on_path/4 follow from them (derived in the final part).
% =============================================================================
#program step(t).
place(t,P)    :- at_place(t,P,_).
rotation(t,R) :- at_place(t,_,R).

#program base.
#show place/2.
#show rotation/2.
#show segment/4.
#show on_path/4.
