% =============================================================================
% causal.lp -- the map choice, A2 determinism, A3 reversibility.
%
% The only choice of a candidate map: each visit T is a new place (named T,
% rotation 0) or is at the place of an earlier visit P, under a rotation R
% that A1 allows.  Everything else is derived, so each answer set is exactly
% one candidate map (SPEC section 2).
% =============================================================================

1 { at_place(T,T,0) ; at_place(T,P,R) : may_be(T,P,R) } 1 :- step(T), visit(T).
new_place(T) :- step(T), at_place(T,T,0).
:- step(T), at_place(T,P,_), P < T, not new_place(P).

% node(T,I,P,D): dstate I of visit T is dstate D of its place P.
node(T,I,P,D) :- step(T), at_place(T,P,R), k(T,K), law(T,I,_), D = (I+R)\K.

% An observation is one directed travel between place nodes: the travel
% arriving at T is observation (T,0), from src to dst.
src(T,0,P,D) :- step(T), arr(T,V,I,_), node(V,I,P,D).
dst(T,0,Q,E) :- step(T), arr(T,_,_,J), node(T,J,Q,E).

% -----------------------------------------------------------------------------
% A3 reversibility: if leaving (P,D) arrives at (Q,E), then leaving
% (Q, reverse E) arrives at (P, reverse D).  Encoded as a second, implied
% observation (T,1) of each travel, which A2 below treats like an observed
% one; together with A2 this also means that no two different departures
% arrive at the same (Q,E).
% -----------------------------------------------------------------------------
src(T,1,Q,E) :- step(T), a3 = 1, arr(T,_,_,J), rev(T,J,J2), node(T,J2,Q,E).
dst(T,1,P,D) :- step(T), a3 = 1, arr(T,V,I,_), rev(V,I,I2), node(V,I2,P,D).

% -----------------------------------------------------------------------------
% A2 determinism: leaving place P along dstate D always arrives at the same
% place Q on the same dstate E.  Observations are ordered by 2*step+direction;
% each new observation is compared with every earlier one (and the implied
% observation of a travel with its observed one).
% -----------------------------------------------------------------------------
same_src(T,X,U,Y) :- step(T), src(T,X,P,D), src(U,Y,P,D), 2*U+Y < 2*T+X.
same_dst(T,X,U,Y) :- step(T), same_src(T,X,U,Y), dst(T,X,Q,E), dst(U,Y,Q,E).
:- step(T), a2 = 1, same_src(T,X,U,Y), not same_dst(T,X,U,Y).
