% =============================================================================
% topology.lp -- A4 paths (counting) and A5 order.
% =============================================================================

% -----------------------------------------------------------------------------
% A4 paths: travel keeps the path and its direction, reverse keeps the path
% and flips it.  A path is a class of (place, dstate) nodes joined this way;
% every dstate of every place lies on exactly one path, and a fragment no
% segment joins to another place is a path of its own.
%
% Counting paths needs no closure: each place brings K/2 fragments, each
% undirected segment joins two fragments, each fragment has at most one
% segment per direction (A2) and the fragments joined by segments form no
% cycle (A5), so fragments and segments form a forest of chains and
%     paths = fragments - segments.
% A travel makes a new segment unless an earlier observation already left
% its source node.  The classes themselves (on_path/4) are shown by
% display.lp; A4's statement that no node faces both ways is below.
% -----------------------------------------------------------------------------
fragments(T,K/2)  :- step(T), new_place(T), k(T,K).
known_segment(T)  :- step(T), same_src(T,0,U,_), U < T.
known_segment(T)  :- step(T), a2_witnessed(T,0).   % an earlier visit's observation (causal.lp)
% At a busy place (A2 by node bits, causal.lp) there are no same_src pairs:
% the travel into T is known when (T,0) is not the first observation from
% its node.  The first is found one bit of the order 2T+X at a time, from
% the top: a2_first(L,T,X) holds while (T,X) agrees on bits >= L with the
% smallest order from its node; a2_zero(L,P,D) says that smallest order has
% bit L 0.  Levels depend only on higher levels (no loop); ground size
% bits x src.
a2_obs(T,X)         :- a2_busy_obs(T,X).
a2_obits(B)         :- B = #min{ X : X = 1..30, 2**X > M }, M = #max{ 2*T+1 : a2_obs(T,_) }.
a2_obit(T,X,L)      :- a2_obs(T,X), a2_obits(B), L = 0..B-1, ((2*T+X)/(2**L))\2 = 1.
a2_first(B,T,X)     :- a2_obs(T,X), a2_obits(B).
a2_zero(L,P,D)      :- a2_first(L+1,T,X), L >= 0, not a2_obit(T,X,L), src(T,X,P,D), a2_busy(P).
a2_first(L,T,X)     :- a2_first(L+1,T,X), L >= 0, not a2_obit(T,X,L).
a2_first(L,T,X)     :- a2_first(L+1,T,X), L >= 0, a2_obit(T,X,L), src(T,X,P,D), a2_busy(P),
                       not a2_zero(L,P,D).
known_segment(T)    :- step(T), a2_obs(T,0), src(T,0,P,D), a2_busy(P), not a2_first(0,T,0).
new_segment(T)    :- step(T), arrived(T), not known_segment(T), not mp_phantom(T),
                     not mp_passed(T).   % hooks of misperception.lp (M4, M7)

% A4, no node faces both ways along its path.  With A1, A2, A3 and A5 on
% this holds in every map, so nothing is ground for it: A1 maps reverses
% onto reverses, so a travel's implied observation (A3) runs between the
% reverses of its nodes; A2 and A3 give every node at most one segment out
% and one in, so a class is a chain of nodes with its reverse chain; a new
% segment joins two chains, and it can only give a node both directions
% when it runs from a node to its own reverse at the same place, a walk in
% one direction through that place twice, which A5 forbids.
% (tests/test_a4_a5.py checks this on every example with every other switch.)
% With one of them off, A4 is checked where a class can change, at the
% segments of step T: from dst(T,0) (direction pos) walk over every segment
% known so far, both ways (kept), and every reverse (flipped); the new
% class is consistent unless a node is reached with both directions.
flip(pos,neg). flip(neg,pos).
a4_walk(T,Q,E,pos)   :- step(T), a4 = 1, a1 + a2 + a3 + a5 < 4, dst(T,0,Q,E).
a4_walk_obs(T,U,Y,S) :- step(T), a4_walk(T,P,D,S), src(U,Y,P,D), U <= T.
a4_walk_obs(T,U,Y,S) :- step(T), a4_walk(T,P,D,S), dst(U,Y,P,D), U <= T.
a4_walk(T,P,D,S)     :- step(T), a4_walk_obs(T,U,Y,S), src(U,Y,P,D).
a4_walk(T,P,D,S)     :- step(T), a4_walk_obs(T,U,Y,S), dst(U,Y,P,D).
a4_walk(T,P,D2,S2)   :- step(T), a4_walk(T,P,D,S), rev(P,D,D2), flip(S,S2).
:- step(T), a4_walk(T,P,D,pos), a4_walk(T,P,D,neg).

% -----------------------------------------------------------------------------
% A5 order: along a path in one direction the places are strictly ordered:
% following segments (observed, or implied by A3) in one direction never
% returns to a place already on the walk.
%
% Two encodings of the same axiom.  The walk (online, a5_walk = 1, and
% whenever A1, A2 or A3 is off) checks each step's new segment; the chain
% labels (single-shot, a5_walk = 0, with A1, A2 and A3 on) check the whole
% map at once in ground size linear in the candidate nodes.
%
% Walk.  The travel arriving at T adds segment src -> dst (and its A3
% reverse).  A walk that repeats a place and uses no segment of step T was
% checked at an earlier step, so it suffices to walk on from T's segment in
% both directions over the segments known so far: ahead(T,0,Q) are the
% places reached forward from dst (dst's place included), ahead(T,1,Q) the
% places behind src (src's place included).  A place on both sides repeats.
% Every step walks over every node its path may reach: cubic in visits.
% -----------------------------------------------------------------------------
a5_by_walk :- a5 = 1, a5_walk + 3 - a1 - a2 - a3 > 0.
% A witnessed observation (causal.lp) is an earlier one's segment: a step
% whose two observations are witnessed adds no segment and walks nowhere,
% and a walk follows the roots alone (a witnessed one has a root's nodes).
a5_known(T)       :- step(T), a2_witnessed(T,0), a2_witnessed(T,1).
walk(T,X,Q,E)     :- step(T), a5_by_walk, dst(T,X,Q,E), not a5_known(T).
walk_obs(T,X,U,Y) :- step(T), walk(T,X,Q,E), src(U,Y,Q,E), U <= T, not a2_witnessed(U,Y).
walk(T,X,Q,E)     :- step(T), walk_obs(T,X,U,Y), dst(U,Y,Q,E).
ahead(T,X,Q)      :- step(T), walk(T,X,Q,_).
ahead(T,1,P)      :- step(T), a5_by_walk, src(T,0,P,_), not a5_known(T).
:- step(T), a5_by_walk, ahead(T,0,Q), ahead(T,1,Q).

% Chain labels.  With A1 (reverses onto reverses), A2 and A3, every node
% (P,D) has at most one segment out and one in, and (P,D) -> (Q,E) comes
% with (Q,rev E) -> (P,rev D): the segments form node chains and cycles, and
% a chain C and its reverse chain together hold the nodes of the fragments
% of one path.  A5 then says exactly:
%   (a) no segment from a place to itself (a walk of one segment);
%   (b) no cycle: every chain has a start, a node no segment arrives at;
%   (c) no two fragments of one place on one path.  Fragments F and G of P
%       are on one path when F's smaller node is on the chain of G's smaller
%       node or of its reverse; a chain is named by its start.
% (A chain with a node and its reverse has, halfway, a segment from a node
% to its own reverse, case (a).)  c5_label(P,D,L): bit L of the value of the
% start of (P,D)'s chain, carried along segments through the observations,
% so the ground size is bits x (src + dst), with no pair of nodes.
% tests/test_a5_encodings.py checks that both encodings give the same
% candidate maps.
% -----------------------------------------------------------------------------
a5_by_chain :- a5 = 1, a5_walk = 0, a1 + a2 + a3 = 3.
c5_valued        :- a5_by_chain.
c5_valued        :- a2_by_bits.   % A2 by node bits (causal.lp) uses the same values
c5_kspan(2**B)   :- c5_valued, B = #min{ X : X = 0..5, 2**X >= M }, M = #max{ K : k(_,K) }.
c5_value(P,D,V)  :- c5_valued, law(P,D,_), c5_kspan(S), V = P*S + D.
c5_bits(B)       :- B = #min{ X : X = 1..30, 2**X > M }, M = #max{ V : c5_value(_,_,V) }.
c5_one(P,D,L)    :- c5_value(P,D,V), c5_bits(B), L = 0..B-1, (V/(2**L))\2 = 1.
c5_node(P,D)     :- a5_by_chain, new_place(P), law(P,D,_).
c5_segment(T,X)  :- a5_by_chain, src(T,X,_,_).
c5_entered(Q,E)  :- c5_segment(T,X), dst(T,X,Q,E).
c5_start(P,D)    :- c5_node(P,D), not c5_entered(P,D).
% (a)
c5_src_place(T,X,P) :- a5_by_chain, src(T,X,P,_).
:- c5_src_place(T,X,P), dst(T,X,P,_).
% (b): reached from a start, one node after the other.
c5_from_start(P,D) :- c5_start(P,D).
c5_obs_started(T,X) :- src(T,X,P,D), c5_from_start(P,D).
c5_from_start(Q,E) :- c5_obs_started(T,X), dst(T,X,Q,E).
:- c5_node(P,D), not c5_from_start(P,D).
% (c): the label is the start's value, bit by bit.
% From the command line with on_path/4 shown, display.lp already labels
% every fragment by its class's smallest possible root (c5_by_display):
% two fragments of one place are on one path exactly when those labels
% are equal, so (c) is checked on them and the chain-start labels are not
% ground (one set of label closures instead of two; the same maps,
% tests/test_display.py and tests/test_agreement.py).  The library and
% the online abducer do not load display.lp and use the labels below.
#defined c5_by_display/0.
c5_label(P,D,L)  :- not c5_by_display, c5_start(P,D), c5_one(P,D,L).
c5_obs_label(T,X,L) :- src(T,X,P,D), c5_label(P,D,L).
c5_label(Q,E,L)  :- c5_obs_label(T,X,L), dst(T,X,Q,E).
c5_pair(P,A,B)   :- a5_by_chain, rev(P,A,A2), A < A2, rev(P,B1,B2), B1 < B2, A < B1,
                    B = (B1;B2).
c5_apart(P,A,B)  :- c5_pair(P,A,B), c5_label(P,A,L), not c5_label(P,B,L).
c5_apart(P,A,B)  :- c5_pair(P,A,B), c5_label(P,B,L), not c5_label(P,A,L).
:- not c5_by_display, c5_pair(P,A,B), new_place(P), not c5_apart(P,A,B).
c5_fpair(P,A,B)  :- c5_by_display, rev(P,A,A2), A < A2, rev(P,B,B2), B < B2, A < B.
c5_fapart(P,A,B) :- c5_fpair(P,A,B), dn_lbit(P,A,L,X), dn_lbit(P,B,L,1-X).
:- c5_fpair(P,A,B), new_place(P), not c5_fapart(P,A,B).
