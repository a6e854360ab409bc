% =============================================================================
% causal.lp -- the map choice, A2 determinism, A3 reversibility.
%
% The only choice of a candidate map: each visit T is a new place (named T,
% rotation 0) or is at the place of an earlier visit P, under a rotation R
% that A1 allows.  Everything else is derived, so each answer set is exactly
% one candidate map (SPEC section 2).
% =============================================================================

% Hooks of misperception.lp (kinds M2-M6; empty when it is off or left out):
% mp_option(T,C) other explanations of visit T the choice may take,
% mp_star(T) T's star is aligned with its place's by a missing or an extra
% fragment (node/4 then comes from misperception.lp), mp_phantom(T) T is no
% place, mp_depart(T,_) / mp_arrive(T,_) the travel arriving at T was misread,
% mp_passed(T) the travel arriving at T passed a place unseen (kind M7: it
% joins no two places, so it makes no observation).
#defined mp_option/2.  #defined mp_star/1.  #defined mp_phantom/1.
#defined mp_depart/2.  #defined mp_arrive/2.  #defined mp_passed/1.

1 { at_place(T,T,0) ; at_place(T,P,R) : may_be(T,P,R) ;
    mp_choice(T,C) : mp_option(T,C) } 1 :- step(T), visit(T).
new_place(T) :- step(T), at_place(T,T,0).
:- step(T), at_place(T,P,_), P < T, not new_place(P).

% node(T,I,P,D): dstate I of visit T is dstate D of its place P.
node(T,I,P,D) :- step(T), at_place(T,P,R), k(T,K), law(T,I,_), D = (I+R)\K, not mp_star(T).

% An observation is one directed travel between place nodes: the travel
% arriving at T is observation (T,0), from src to dst.  left_by(T,V,I): it
% left visit V along I; came_by(T,J): it arrived on T's dstate J (as the
% facts say, unless misperception.lp judges them misread).
left_by(T,V,I) :- step(T), arr(T,V,I,_), not mp_depart(T,_), not mp_phantom(V), not mp_passed(T).
came_by(T,J)   :- step(T), arr(T,_,_,J), not mp_arrive(T,_), not mp_passed(T).
src(T,0,P,D) :- step(T), left_by(T,V,I), node(V,I,P,D), not mp_phantom(T).
dst(T,0,Q,E) :- step(T), came_by(T,J), node(T,J,Q,E).

% -----------------------------------------------------------------------------
% A3 reversibility: if leaving (P,D) arrives at (Q,E), then leaving
% (Q, reverse E) arrives at (P, reverse D).  Encoded as a second, implied
% observation (T,1) of each travel, which A2 below treats like an observed
% one; together with A2 this also means that no two different departures
% arrive at the same (Q,E).
% -----------------------------------------------------------------------------
src(T,1,Q,E) :- step(T), a3 = 1, came_by(T,J), rev(T,J,J2), node(T,J2,Q,E).
dst(T,1,P,D) :- step(T), a3 = 1, left_by(T,V,I), rev(V,I,I2), node(V,I2,P,D), not mp_phantom(T).

% -----------------------------------------------------------------------------
% A2 determinism: leaving place P along dstate D always arrives at the same
% place Q on the same dstate E.  Observations are ordered by 2*step+direction;
% each new observation is compared with every earlier one (and the implied
% observation of a travel with its observed one).
% -----------------------------------------------------------------------------
same_src(T,X,U,Y) :- step(T), src(T,X,P,D), src(U,Y,P,D), 2*U+Y < 2*T+X.
same_dst(T,X,U,Y) :- step(T), same_src(T,X,U,Y), dst(T,X,Q,E), dst(U,Y,Q,E).
:- step(T), a2 = 1, same_src(T,X,U,Y), not same_dst(T,X,U,Y).
