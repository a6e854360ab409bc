% =============================================================================
% appearance.lp -- A9 appearance (extension, docs/SPEC-extensions.md).
%
% Optional facts from a panoramic camera (bridge/appearance.py): for a pair
% of visits U, V (written U < V; either order is read as the same pair)
%     looks_same(U,V).       their panoramas match under some rotation
%     looks_different(U,V).  they match under no rotation
% A pair with neither fact is unknown (no camera, or a score in the margin).
%
% The switch `appearance` says what "looks the same" means to the abducer:
%     0  off:  the facts are ignored;
%     1  hard (default): a place looks the same at every visit, so two visits
%        that look different are never one place (cf. V1 of the view mode);
%     2  soft: a preference below places and paths (priority 0): among the
%        maps the SPEC's policy prefers, fewest one-place pairs that look
%        different, most one-place pairs that look the same.
%     3  repair: fewest one-place pairs that look different FIRST (priority
%        3, above places), then the SPEC's policy. Used by the online driver
%        when hard mode leaves no map: the clashes of this mode's preferred
%        map are the fewest looks_different facts to drop.
% looks_same is never a hard constraint: two places may look alike
% (perceptual aliasing), which is what the map abducer is for.
%
% Files without these facts: a9_* atoms are never derived, the constraint
% and the minimize are empty, and every answer of the SPEC is unchanged.
%
% Step convention: the facts of a pair belong to its later visit T (they
% arrive with it online, Observations.for_visit); every atom here contains T.
% =============================================================================

#defined looks_same/2.  #defined looks_different/2.

% a9_diff(T,U) / a9_same(T,U): earlier visit U and visit T look different /
% the same (both orders of writing accepted).
a9_diff(T,U) :- step(T), appearance > 0, looks_different(U,T), U < T.
a9_diff(T,U) :- step(T), appearance > 0, looks_different(T,U), U < T.
a9_same(T,U) :- step(T), appearance = 2, looks_same(U,T), U < T.
a9_same(T,U) :- step(T), appearance = 2, looks_same(T,U), U < T.

% a9_clash(T,U): the map puts T and U, which look different, at one place.
% a9_merge(T,U): the map puts T and U, which look the same, at one place.
% (at_place(U,U,0) when U names its place, so this also covers T at U's place.)
a9_clash(T,U) :- step(T), a9_diff(T,U), at_place(T,P,_), at_place(U,P,_).
a9_merge(T,U) :- step(T), a9_same(T,U), at_place(T,P,_), at_place(U,P,_).

% Hard: a place looks the same at every visit.
:- step(T), appearance = 1, a9_clash(T,U).

% Soft: priority 0, below fewest places (2) and fewest paths (1).
#minimize { 1@0,T,U,a9_clash : a9_clash(T,U), appearance = 2, step(T) ;
           -1@0,T,U,a9_merge : a9_merge(T,U), step(T) }.

% Repair: fewest clashes above everything else (priority 3).
#minimize { 1@3,T,U,a9_clash : a9_clash(T,U), appearance = 3, step(T) }.
