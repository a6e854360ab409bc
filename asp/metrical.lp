% =============================================================================
% metrical.lp -- A6 lengths and A7 headings (local metrical information).
% =============================================================================

% -----------------------------------------------------------------------------
% A6 metrical (active when travel_length is given): all travels the map puts
% on one segment (either direction) have lengths within
% max(len_abs, len_rel% of the longer).  Two travels are on one segment
% exactly when one of their observations leaves the same node (A2, A3).  The
% longer of L and M is (L + M + |L-M|) / 2, so the relative test reads
% |L-M| * 200 > len_rel * (L + M + |L-M|).
% -----------------------------------------------------------------------------
% map_len(T,L): length of the travel the map sees arriving at T (tlen, or
% with a phantom place before T the joined travel, misperception.lp).
map_len(T,L)      :- step(T), tlen(T,L), arr(T,V,_,_), not mp_phantom(V).
length_clash(T,U) :- step(T), map_len(T,L), map_len(U,M), U < T,
                     |L-M| > len_abs, |L-M| * 200 > len_rel * (L + M + |L-M|).
% The clashing pairs' nodes are compared (same_src has no pair at a place
% with A2 by node bits, nor with a witnessed observation, causal.lp).
:- step(T), a6 = 1, length_clash(T,U), src(T,X,P,D), src(U,Y,P,D).

% -----------------------------------------------------------------------------
% A7 heading consistency (active when heading is given): two visits U and T
% of one place in the same trace, N travels apart, see the same dstates of
% the place at headings within head_tol + head_drift * sqrt(N) degrees
% (circular difference).  a7_differs(T,U,D): some dstate I of T and dstate
% (I+D) mod K of U are further apart than that; T at rotation R and U at
% rotation S of one place see T's I as U's (I+R-S) mod K.  The test compares
% squares to stay in integers:  c > tol + drift*sqrt(N)  iff
% c > tol and (c - tol)^2 > drift^2 * N.  Visits in different traces are never
% compared: their frames are unrelated.  local.lp also uses a7_differs to
% prune the rotations of T against P itself (P has rotation 0).
% -----------------------------------------------------------------------------
a7_differs(T,U,D) :- step(T), a7 = 1, same_trace(T,U,N), k(T,K), k(U,K), D = 0..K-1,
                     hd(T,I,A), hd(U,(I+D)\K,B), C = 180 - |(|A-B|) - 180|,
                     C > head_tol, (C-head_tol)*(C-head_tol) > head_drift*head_drift*N.
:- step(T), a7_differs(T,U,D), at_place(T,P,R), at_place(U,P,S), k(T,K), D = (R-S+K)\K,
   not mp_star(T), not mp_star(U).   % a star misperceived by a fragment: misperception.lp
