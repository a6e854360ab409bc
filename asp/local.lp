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
% (With misperception on, laws may be misread (misperception.lp, M1), so every
% earlier visit of the same K is a candidate.)  cand_key(T,C): the key two
% visits must share to be one place, the signature or the number of dstates.
cand_key(T,sig(S)) :- step(T), a1 = 1, misperception = 0, star_sig(T,S).
cand_key(T,k(K))   :- step(T), a1 = 0, k(T,K).
cand_key(T,k(K))   :- step(T), a1 = 1, misperception != 0, k(T,K).
% A place is named by its first visit, so only a visit that may be a new
% place may name one: a retraced visit (causal.lp) never does.  A free visit
% chooses among the earlier nameable visits of its key; a retraced one is at
% a place its retrace source may be at (name_of), and A1 is checked there.
nameable(P,C) :- step(P), cand_key(P,C), not retraced(P).
rotation_candidate(T,P,R) :- step(T), cand_key(T,C), nameable(P,C), P < T, not retraced(T),
                             k(T,K), R = 0..K-1.
rotation_candidate(T,P,R) :- step(T), retraced(T,X,_), name_of(X,P), cand_key(T,C),
                             cand_key(P,C), k(T,K), R = 0..K-1.
name_of(T,T) :- step(T), visit(T), not retraced(T).
name_of(T,P) :- step(T), rotation_candidate(T,P,_), not retraced(T).
name_of(T,P) :- step(T), retraced(T,X,_), name_of(X,P).

#defined mp_law_open/1.
% a1_law(T,P,R,I): the control law of T's dstate I differs from P's.  With
% misperception on (misperception.lp, kind M1) a law misread within its
% class (travelable: midline, leftwall, rightwall; terminal: deadend, none)
% is an error of perception, not a different star, and rules nothing out;
% with misperception=2 also a law misread across the classes (kind M1b).
a1_law(T,P,R,I)   :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     law(T,I,L), not law(P,(I+R)\K,L).
a1_differs(T,P,R) :- step(T), a1_law(T,P,R,_), misperception != 1, misperception != 2,
                     not mp_law_open(T).   % M1o hook: misperception.lp, empty unless mp_laws=1
a1_differs(T,P,R) :- step(T), a1_law(T,P,R,I), misperception = 1, k(T,K),
                     law(T,I,L), law(P,(I+R)\K,M), not mp_same_class(L,M).
a1_differs(T,P,R) :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     rev(T,I,J), not rev(P,(I+R)\K,(J+R)\K).
a1_differs(T,P,R) :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     gap(T,I,G), gap(P,(I+R)\K,H),
                     180 - |(|G-H|) - 180| > head_tol.

% may_be(T,P,R): A1 (and A7 against P itself, see metrical.lp) allow it.
% (and A5 against the visit T came from: at its place the travel would be a
% segment from a place to itself; misperception off, where every travel is
% one.  Part of the pruning before the choice that -c retrace=0 turns off,
% so tests/test_retrace.py compares maps with and without it.)
may_be(T,P,R) :- step(T), rotation_candidate(T,P,R),
                 not a1_differs(T,P,R), not a7_differs(T,P,R), not a5_self(T,P).
a5_self(T,V) :- step(T), retrace = 1, a5 = 1, misperception = 0, arr(T,V,_,_).
