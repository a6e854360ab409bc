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
% The travel arriving at T adds segment src -> dst (and its A3 reverse).  A
% walk that repeats a place and uses no segment of step T was checked at an
% earlier step, so it suffices to walk on from T's segment in both
% directions over the segments known so far: ahead(T,0,Q) are the places
% reached forward from dst (dst's place included), ahead(T,1,Q) the places
% behind src (src's place included).  A place on both sides repeats.
% -----------------------------------------------------------------------------
walk(T,X,Q,E)     :- step(T), a5 = 1, dst(T,X,Q,E).
walk_obs(T,X,U,Y) :- step(T), walk(T,X,Q,E), src(U,Y,Q,E), U <= T.
walk(T,X,Q,E)     :- step(T), walk_obs(T,X,U,Y), dst(U,Y,Q,E).
ahead(T,X,Q)      :- step(T), walk(T,X,Q,_).
ahead(T,1,P)      :- step(T), src(T,0,P,_).
:- step(T), a5 = 1, ahead(T,0,Q), ahead(T,1,Q).
