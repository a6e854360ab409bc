% =============================================================================
% display.lp -- shown atoms (SPEC section 4).  place/2 and rotation/2 are the
% map; segment/4 and on_path/4 follow from them.  Not used by the online
% abducer, which derives segments and paths from the same atoms in Python.
% =============================================================================
place(T,P)    :- at_place(T,P,_).
rotation(T,R) :- at_place(T,_,R).
segment(P,D,Q,E) :- src(T,X,P,D), dst(T,X,Q,E).

% -----------------------------------------------------------------------------
% A4 paths (the classes): linked(P,D,Q,E,S): node (Q,E) is reached from node
% (P,D) by segments (S kept) and reverses (S flipped).  A path is named by
% the smallest node of its class.  A node reached from itself with both
% signs would face both ways along its path: A4 forbids it (A5 already
% excludes every such map; the conformance tests show A4 on its own).
% -----------------------------------------------------------------------------
place_node(P,D) :- new_place(P), law(P,D,_).
flip(pos,neg). flip(neg,pos).
linked(P,D,P,D,pos) :- place_node(P,D).
linked(P,D,Q2,E2,S) :- linked(P,D,Q,E,S), segment(Q,E,Q2,E2).
linked(P,D,Q2,E2,S) :- linked(P,D,Q,E,S), segment(Q2,E2,Q,E).
linked(P,D,Q,E2,S2) :- linked(P,D,Q,E,S), rev(Q,E,E2), flip(S,S2).
not_root(P,D,Q,E)   :- linked(P,D,Q,E,_), linked(P,D,Q2,E2,_), (Q2,E2) < (Q,E).
on_path(P,D,(Q,E),S) :- linked(P,D,Q,E,S), not not_root(P,D,Q,E).
:- a4 = 1, linked(P,D,P,D,neg).

#show place/2.
#show rotation/2.
#show segment/4.
#show on_path/4.
