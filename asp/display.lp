% =============================================================================
% display.lp -- shown atoms (SPEC section 4).  place/2 and rotation/2 are the
% map; segment/4 and on_path/4 follow from them.  Command line only: the
% library derives segments and paths from the same atoms in Python.  Nothing
% here constrains the map (A4's statement is in topology.lp), so the display
% never changes the answer sets (flip/2 is topology.lp's).
% =============================================================================
place(T,P)    :- at_place(T,P,_).
rotation(T,R) :- at_place(T,_,R).
segment(P,D,Q,E) :- src(T,X,P,D), dst(T,X,Q,E).

% -----------------------------------------------------------------------------
% Path classes (A4) without a closure over node pairs.
%
% A path is a class of place nodes (P,D) joined by segments (direction kept)
% and reverses (direction flipped), named by its smallest node.  A closure
% "node reached from node" grounds every pair of nodes times every possible
% segment.  Instead, the smallest node of each class is found one bit at a
% time, from the most significant bit down, with only one-argument
% propagations over the class:
%
%   dn_value(P,D,V)  V = P*dn_kspan + D orders nodes as (P,D) does;
%   dn_cand(L,P,D)   (P,D) agrees with the class minimum on every bit >= L
%                    (dn_cand(dn_bits,...) holds for every node);
%   dn_zero(L,P,D)   some candidate of level L+1 in (P,D)'s class has bit L
%                    equal to 0, so the minimum has bit L = 0.
%
% dn_zero is spread over the class by segments (through the observations
% that make them: linear in src/dst) and reverses.  Each level is a positive
% closure of a unary predicate, and levels depend on higher levels only
% (stratified), so the atoms are a function of the map.  The class minimum
% is the one node left at level 0 (dn_root); its bits at every node of the
% class are the label (bit L is 1 iff not dn_zero(L,...)).  The ground size
% is bits x (src + dst + nodes), plus the join that names each node's root
% (one rule per node and possible root, two label literals each).
% -----------------------------------------------------------------------------
dn_node(P,D) :- new_place(P), law(P,D,_).
dn_kspan(2**B) :- B = #min{ X : X = 0..5, 2**X >= M }, M = #max{ K : k(_,K) }.
dn_value(P,D,V) :- dn_node(P,D), dn_kspan(S), V = P*S + D.
dn_bits(B) :- B = #min{ X : X = 1..30, 2**X > M }, M = #max{ V : dn_value(_,_,V) }.
dn_level(L) :- dn_bits(B), L = 0..B-1.
dn_bit(P,D,L,(V/(2**L))\2) :- dn_value(P,D,V), dn_level(L).

dn_cand(B,P,D) :- dn_node(P,D), dn_bits(B).
dn_zero(L,P,D) :- dn_cand(L+1,P,D), dn_bit(P,D,L,0).
dn_zero_obs(L,T,X) :- dn_zero(L,P,D), src(T,X,P,D).
dn_zero_obs(L,T,X) :- dn_zero(L,P,D), dst(T,X,P,D).
dn_zero(L,P,D) :- dn_zero_obs(L,T,X), src(T,X,P,D).
dn_zero(L,P,D) :- dn_zero_obs(L,T,X), dst(T,X,P,D).
dn_zero(L,P,D2) :- dn_zero(L,P,D), rev(P,D,D2).
dn_cand(L,P,D) :- dn_cand(L+1,P,D), dn_bit(P,D,L,0).
dn_cand(L,P,D) :- dn_cand(L+1,P,D), dn_bit(P,D,L,1), not dn_zero(L,P,D).
dn_root(P,D) :- dn_cand(0,P,D).

% Direction: pos at the root, kept along segments, flipped by reverses.  A
% node that gets both faces both ways along its path (A4, topology.lp,
% forbids it; with -c a4=0 both atoms are shown, as SPEC section 4 reads).
dn_sign(P,D,pos) :- dn_root(P,D).
dn_sign_obs(T,X,S) :- dn_sign(P,D,S), src(T,X,P,D).
dn_sign_obs(T,X,S) :- dn_sign(P,D,S), dst(T,X,P,D).
dn_sign(P,D,S) :- dn_sign_obs(T,X,S), src(T,X,P,D).
dn_sign(P,D,S) :- dn_sign_obs(T,X,S), dst(T,X,P,D).
dn_sign(P,D2,S2) :- dn_sign(P,D,S), rev(P,D,D2), flip(S,S2).

% Naming the root: the label is split into its high and low halves so that
% the join of a node with a possible root tests two atoms, not every bit.
% A root is the smaller node of its fragment (the class holds both) and is
% not after the node it names.
dn_half(H) :- dn_bits(B), H = B/2.
dn_low(P,D,W) :- dn_node(P,D), dn_half(H), W = 0..2**H-1,
                 dn_zero(L,P,D) : dn_level(L), L < H, (W/(2**L))\2 = 0;
                 not dn_zero(L,P,D) : dn_level(L), L < H, (W/(2**L))\2 = 1.
dn_high(P,D,W) :- dn_value(P,D,V), dn_half(H), W = 0..V/(2**H),
                  dn_zero(L,P,D) : dn_level(L), L >= H, (W/(2**(L-H)))\2 = 0;
                  not dn_zero(L,P,D) : dn_level(L), L >= H, (W/(2**(L-H)))\2 = 1.
dn_root_cand(P0,D0,V0) :- dn_value(P0,D0,V0), rev(P0,D0,D1), D0 < D1.
on_path(P,D,(P0,D0),S) :- dn_value(P,D,V), dn_root_cand(P0,D0,V0), V0 <= V, dn_half(H),
                          dn_high(P,D,V0/(2**H)), dn_low(P,D,V0\(2**H)), dn_sign(P,D,S).

#show place/2.
#show rotation/2.
#show segment/4.
#show on_path/4.
