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
% Switch: `-c display_paths=0` shows place/2, rotation/2 and segment/4 only,
% with no on_path/4 (an extension for speed: the classes and their naming
% are most of the command line's ground program and solving time on large
% maps; README, issue 12).  The default, 1, prints SPEC section 4.
#const display_paths = 1.  % [0..1] on_path/4 on the command line: 1 shown (SPEC section 4), 0 left out (faster)

% (dn_value, dn_bits and dn_bit are functions of the facts: every visit
% could name a place.)
dn_node(P,D) :- display_paths = 1, new_place(P), law(P,D,_).
dn_kspan(2**B) :- display_paths = 1, B = #min{ X : X = 0..5, 2**X >= M }, M = #max{ K : k(_,K) }.
dn_value(P,D,V) :- law(P,D,_), dn_kspan(S), V = P*S + D.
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

% Naming the root: dn_lbit(P,D,L,X) is bit L of the label of (P,D).  The
% label is cut into its high bits (>= dn_half) and low bits, each built up
% one bit at a time (dn_high: values not above the node's own value, since
% a root is never after the nodes it names), so that joining a node with a
% possible root tests two atoms.  A root is the smaller node of its
% fragment (the class holds both).  The join is the one part that grows
% with nodes x possible roots (one rule each); there is no recursion in it.
dn_lbit(P,D,L,0) :- dn_zero(L,P,D).
dn_lbit(P,D,L,1) :- dn_node(P,D), dn_level(L), not dn_zero(L,P,D).
dn_half(H) :- dn_bits(B), H = B/2.
dn_low(P,D,0,0) :- dn_node(P,D).
dn_low(P,D,L+1,W+X*(2**L)) :- dn_low(P,D,L,W), dn_lbit(P,D,L,X), dn_half(H), L < H.
dn_high(P,D,B,0) :- dn_node(P,D), dn_bits(B).
dn_high(P,D,L,2*W+X) :- dn_high(P,D,L+1,W), dn_lbit(P,D,L,X), dn_half(H), L >= H,
                        dn_value(P,D,V), 2*W+X <= V/(2**L).
dn_root_key(P0,D0,V0/(2**H),V0\(2**H)) :- dn_value(P0,D0,V0), dn_half(H),
                                          rev(P0,D0,D1), D0 < D1, not dn_arrival(P0,D0).
% The fragment a travel arrives on at a new place is joined to the place the
% travel left, an earlier one: it is never the smallest of its class.
dn_arrival(P,J) :- arr(P,_,_,J).
dn_arrival(P,J2) :- arr(P,_,_,J), rev(P,J,J2).
on_path(P,D,(P0,D0),S) :- dn_half(H), dn_high(P,D,H,W), dn_low(P,D,H,X),
                          dn_root_key(P0,D0,W,X), (P0,D0) <= (P,D), dn_sign(P,D,S).

#show place/2.
#show rotation/2.
#show segment/4.
#show on_path/4.
