% =============================================================================
% display.lp -- shown atoms (SPEC section 4).  place/2 and rotation/2 are the
% map; segment/4 and on_path/4 follow from them.  Command line only: the
% library derives segments and paths from the same atoms in Python.  Nothing
% here constrains the map (A4's statement is in topology.lp), so the display
% never changes the answer sets (flip/2 is topology.lp's).
% =============================================================================
place(T,P)    :- at_place(T,P,_).
rotation(T,R) :- at_place(T,_,R).
% segment/4: the nodes of every observation.  With A1 and A3 on (and
% misperception off) the implied observation (T,1) runs between the
% reverses of the nodes of (T,0) (dn_one_way below), so its segment is the
% reverse of (T,0)'s: half the join of src with dst candidates (about
% 70,000 rules fewer on the 14x14 office).
segment(P,D,Q,E) :- src(T,X,P,D), dst(T,X,Q,E), dn_way(X).
segment(Q,E2,P,D2) :- dn_one_way, segment(P,D,Q,E), rev(P,D,D2), rev(Q,E,E2).

% -----------------------------------------------------------------------------
% Path classes (A4) without a closure over node pairs.
%
% A path is a class of place nodes (P,D) joined by segments (direction kept)
% and reverses (direction flipped), named by its smallest node.  Both nodes
% of a fragment are in one class, so the classes are computed over
% fragments (P,F), F the smaller dstate of the fragment, and the smallest
% node of a class is the smaller node of its smallest fragment.  A closure
% "fragment reached from fragment" grounds every pair of them times every
% possible segment.  Instead, the smallest fragment of each class is found
% one bit at a time, from the most significant bit down, with only
% one-argument propagations over the class:
%
%   dn_value(P,F,V)  the value of a possible root (orders them as (P,F));
%   dn_cand(L,P,F)   (P,F) agrees with the class minimum on every bit >= L
%                    (dn_cand(dn_bits,...) holds for every possible root);
%   dn_zero(L,P,F)   some candidate of level L+1 in (P,F)'s class has bit L
%                    equal to 0, so the minimum has bit L = 0.
%
% Each level is a positive closure of a unary predicate, and levels depend
% on higher levels only (stratified), so the atoms are a function of the
% map.  The class minimum is the one fragment left at level 0 (dn_root);
% its bits at every fragment of the class are the label (bit L is 1 iff
% not dn_zero(L,...)).  The ground size is bits x (src + dst + fragments),
% plus the join that names each fragment's root (one rule per fragment,
% possible root and direction).
%
% How a level is spread.  With A1, A2, A3 and A5 on (and misperception
% off) the segments form node chains: every node has at most one segment
% out and one in, no chain is a cycle, and a chain C comes with its
% reverse chain C' (the reverses of C's nodes, backwards); C and C' hold
% the two nodes of every fragment of one path.  Then spreading forward
% along the segments alone (src -> dst, dn_fw) from both nodes of a seed
% reaches a node of every fragment of the class: a fragment after the
% seed on C by C, one before it by C' (its other node comes after the
% seed's other node).  A forward closure along chains that have no cycle
% has no positive loop in any model, which the solver checks far more
% cheaply than the closure through src and dst both ways (kept for the
% axiom switches, dn_zero_obs: the 10x10 office solves in about half the
% CPU time, docs/results/issue12-session8.md).  The direction is spread
% the same way (dn_pfw: pos from the root's smaller node, neg from its
% other node).
% -----------------------------------------------------------------------------
% Switch: `-c display_paths=0` shows place/2, rotation/2 and segment/4 only,
% with no on_path/4 (an extension for speed: the classes and their naming
% are most of the command line's ground program and solving time on large
% maps; README, issue 12).  The default, 1, prints SPEC section 4.
#const display_paths = 1.  % [0..1] on_path/4 on the command line: 1 shown (SPEC section 4), 0 left out (faster)

% (dn_fr, dn_root_ok, dn_value, dn_bits and dn_bit are functions of the
% facts.)  dn_fr(P,D,F): node (P,D) is of fragment F.
dn_fr(P,D,D) :- rev(P,D,D2), D < D2.
dn_fr(P,D2,D) :- rev(P,D,D2), D < D2.
dn_frag(P,F) :- display_paths = 1, new_place(P), rev(P,F,F2), F < F2.
% Possible roots: a fragment of a visit that may name a place (name_of,
% local.lp), other than the fragment its travel arrived on.  That one is
% joined to the place the travel left, an earlier one, so it is never the
% smallest of its class (with misperception on, a travel may make no
% segment, and every fragment may be a root).  The class minimum is
% always a possible root, so only possible roots take part in the minimum
% (dn_cand), and only they are numbered: dn_value(P,F,V), V the rank of
% (P,F) among the possible roots, orders them as (P,F) does.
dn_arrival(P,F) :- misperception = 0, arr(P,_,_,J), dn_fr(P,J,F).
dn_root_ok(P,F) :- display_paths = 1, name_of(P,P), dn_fr(P,F,F), not dn_arrival(P,F).
dn_value(P,F,V) :- dn_root_ok(P,F), V = #count{ P2,F2 : dn_root_ok(P2,F2), (P2,F2) < (P,F) }.
% dn_bound(P,F,V): no root of fragment (P,F) has a value above V (a root
% is never after the fragments it names).
dn_bound(P,F,V-1) :- name_of(P,P), dn_fr(P,F,F), display_paths = 1,
                     V = #count{ P2,F2 : dn_root_ok(P2,F2), (P2,F2) <= (P,F) }.
dn_bits(B) :- B = #min{ X : X = 1..30, 2**X > M }, M = #max{ V : dn_value(_,_,V) }.
dn_level(L) :- dn_bits(B), L = 0..B-1.
dn_bit(P,F,L,(V/(2**L))\2) :- dn_value(P,F,V), dn_level(L).

% dn_way(X): the observations (T,X) the classes are spread through.  With A1
% (reverses onto reverses) and A3, the implied observation (T,1) of a travel
% runs between the reverses of the nodes of (T,0): the same two fragments,
% and the same directions once reverses flip them, so (T,0) alone spreads
% every class (half the closure; with misperception on a star aligned by a
% fragment may not map reverses onto reverses, so both are used).
dn_one_way :- a1 = 1, a3 = 1, misperception = 0.
dn_way(0).
dn_way(1) :- not dn_one_way.

% Forward along chains (dn_fw) with A1, A2, A3, A5 on and misperception
% off; else through src and dst both ways (dn_zero_obs).
dn_directed :- a1 = 1, a2 = 1, a3 = 1, a5 = 1, misperception = 0.
% The labels (dn_lbit below) are then those of the classes in every map
% that satisfies A1, A2 and A3, whatever A5 says, so topology.lp checks
% A5's case (c) on them (c5_by_display) instead of grounding its own.
c5_by_display :- dn_directed, a5_by_chain, display_paths = 1.
dn_cand(B,P,F) :- dn_frag(P,F), dn_root_ok(P,F), dn_bits(B).
dn_zero(L,P,F) :- dn_cand(L+1,P,F), dn_bit(P,F,L,0).
dn_zero_obs(L,T,X) :- not dn_directed, dn_zero(L,P,F), dn_fr(P,D,F), src(T,X,P,D), dn_way(X).
dn_zero_obs(L,T,X) :- not dn_directed, dn_zero(L,P,F), dn_fr(P,D,F), dst(T,X,P,D), dn_way(X).
dn_zero(L,P,F) :- dn_zero_obs(L,T,X), src(T,X,P,D), dn_fr(P,D,F).
dn_zero(L,P,F) :- dn_zero_obs(L,T,X), dst(T,X,P,D), dn_fr(P,D,F).
dn_fw(L,P,D) :- dn_directed, dn_cand(L+1,P,F), dn_bit(P,F,L,0), dn_fr(P,D,F).
dn_fw_obs(L,T,X) :- dn_fw(L,P,D), src(T,X,P,D).
dn_fw(L,Q,E) :- dn_fw_obs(L,T,X), dst(T,X,Q,E).
dn_zero(L,P,F) :- dn_fw(L,P,D), dn_fr(P,D,F).
dn_cand(L,P,F) :- dn_cand(L+1,P,F), dn_bit(P,F,L,0).
dn_cand(L,P,F) :- dn_cand(L+1,P,F), dn_bit(P,F,L,1), not dn_zero(L,P,F).
dn_root(P,F) :- dn_cand(0,P,F).

% Direction: pos at the root (the smaller node of the smallest fragment),
% kept along segments, flipped by reverses (dn_pfw forward along chains
% from both nodes of the root, as dn_fw).  A node that gets both faces
% both ways along its path (A4, topology.lp, forbids it; with -c a4=0 both
% atoms are shown, as SPEC section 4 reads).
dn_sign(P,F,pos) :- not dn_directed, dn_root(P,F).
dn_sign_obs(T,X,S) :- not dn_directed, dn_sign(P,D,S), src(T,X,P,D), dn_way(X).
dn_sign_obs(T,X,S) :- not dn_directed, dn_sign(P,D,S), dst(T,X,P,D), dn_way(X).
dn_pfw(P,F,pos) :- dn_directed, dn_root(P,F).
dn_pfw(P,F2,neg) :- dn_directed, dn_root(P,F), rev(P,F,F2).
dn_pfw_obs(T,X,S) :- dn_pfw(P,D,S), src(T,X,P,D).
dn_pfw(Q,E,S) :- dn_pfw_obs(T,X,S), dst(T,X,Q,E).
dn_sign(P,D,S) :- dn_pfw(P,D,S).
dn_sign(P,D2,S2) :- dn_pfw(P,D,S), rev(P,D,D2), flip(S,S2).
dn_sign(P,D,S) :- dn_sign_obs(T,X,S), src(T,X,P,D).
dn_sign(P,D,S) :- dn_sign_obs(T,X,S), dst(T,X,P,D).
dn_sign(P,D2,S2) :- not dn_directed, dn_sign(P,D,S), rev(P,D,D2), flip(S,S2).

% Naming the root: the name is found once per fragment (P,F) and shown for
% both its nodes.  dn_lbit(P,F,L,X) is bit L of the label of (P,F).  The
% label is cut into its high bits (>= dn_half) and low bits, each built up
% one bit at a time (dn_high: values not above dn_bound, since a root is
% never after the fragments it names); the high half is joined with the
% direction of the fragment's smaller node (dn_high_sign), so that naming a
% root tests two atoms.  The join is the one part that grows with fragments
% x possible roots (one rule each and direction; there is no recursion in
% it); the shown on_path/4 of both nodes has that one atom as its
% condition, so showing adds nothing to solve.
dn_lbit(P,F,L,0) :- dn_zero(L,P,F).
dn_lbit(P,F,L,1) :- dn_frag(P,F), dn_level(L), not dn_zero(L,P,F).
dn_half(H) :- dn_bits(B), H = B/2.
dn_low(P,F,0,0) :- dn_frag(P,F).
dn_low(P,F,L+1,W+X*(2**L)) :- dn_low(P,F,L,W), dn_lbit(P,F,L,X), dn_half(H), L < H.
dn_high(P,F,B,0) :- dn_frag(P,F), dn_bits(B).
dn_high(P,F,L,2*W+X) :- dn_high(P,F,L+1,W), dn_lbit(P,F,L,X), dn_half(H), L >= H,
                        dn_bound(P,F,V), 2*W+X <= V/(2**L).
dn_high_sign(P,F,W,S) :- dn_half(H), dn_high(P,F,H,W), dn_sign(P,F,S).
dn_root_key(P0,F0,V0/(2**H),V0\(2**H)) :- dn_value(P0,F0,V0), dn_half(H).
dn_named(P,F,(P0,F0),S) :- dn_high_sign(P,F,W,S), dn_root_key(P0,F0,W,X),
                           (P0,F0) <= (P,F), dn_half(H), dn_low(P,F,H,X).
#show on_path(P,F,R,S) : dn_named(P,F,R,S).
#show on_path(P,F2,R,S2) : dn_named(P,F,R,S), rev(P,F,F2), flip(S,S2).

#show place/2.
#show rotation/2.
#show segment/4.
