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
% its source node.  The classes themselves (on_path/4), and A4's statement
% that no node faces both ways along its path, are in display.lp.
% -----------------------------------------------------------------------------
fragments(T,K/2)  :- step(T), new_place(T), k(T,K).
known_segment(T)  :- step(T), same_src(T,0,U,_), U < T.
new_segment(T)    :- step(T), arrived(T), not known_segment(T), not mp_phantom(T).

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
walk(T,X,Q,E)     :- step(T), dst(T,X,Q,E).
walk_obs(T,X,U,Y) :- step(T), walk(T,X,Q,E), src(U,Y,Q,E), U <= T.
walk(T,X,Q,E)     :- step(T), walk_obs(T,X,U,Y), dst(U,Y,Q,E).
ahead(T,X,Q)      :- step(T), walk(T,X,Q,_).
ahead(T,1,P)      :- step(T), src(T,0,P,_).
:- step(T), a5 = 1, ahead(T,0,Q), ahead(T,1,Q).
