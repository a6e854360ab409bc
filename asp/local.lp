% =============================================================================
% local.lp -- A1 local topology (SPEC section 2).
%
% A1: visit T can be at the place named by an earlier visit P under rotation
% R (T's dstate I is P's dstate (I+R) mod K) only if the stars are equal
% under R: the same number K of dstates, the same control law at every index,
% reverse pairs onto reverse pairs, and, where both have headings, the same
% radial angles (clockwise angle from each dstate to the next) within
% head_tol.  Radial angles need no shared frame, so A1 holds across traces.
% A symmetric star admits several rotations; each is a different candidate.
% =============================================================================

% star_sig(T,S): the multiset of T's control laws as one number (base 32,
% K < 32).  Stars equal under a rotation have equal multisets, so with A1 on
% only earlier visits of the same signature are rotation candidates: the
% grounder joins on S instead of testing every earlier visit of the same K.
law_code(midline,1). law_code(leftwall,32). law_code(rightwall,1024).
law_code(deadend,32768). law_code(none,1048576).
star_sig(T,S) :- step(T), visit(T), S = #sum{ C,I : law(T,I,L), law_code(L,C) }.
rotation_candidate(T,P,R) :- step(T), a1 = 1, star_sig(T,S), star_sig(P,S), P < T,
                             k(T,K), k(P,K), R = 0..K-1.
rotation_candidate(T,P,R) :- step(T), a1 = 0, k(T,K), k(P,K), P < T, R = 0..K-1.

a1_differs(T,P,R) :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     law(T,I,L), not law(P,(I+R)\K,L).
a1_differs(T,P,R) :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     rev(T,I,J), not rev(P,(I+R)\K,(J+R)\K).
a1_differs(T,P,R) :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     gap(T,I,G), gap(P,(I+R)\K,H),
                     180 - |(|G-H|) - 180| > head_tol.

% may_be(T,P,R): A1 (and A7 against P itself, see metrical.lp) allow it.
may_be(T,P,R) :- step(T), rotation_candidate(T,P,R),
                 not a1_differs(T,P,R), not a7_differs(T,P,R).
