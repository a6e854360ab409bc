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
% a1_gap(T,P,R,C): a radial angle of T and P's under R differ by C > head_tol
% degrees.  That rules the rotation out, unless misperception's M1g (a bent
% star, misperception.lp, mp_bend) reads it as a dstate misread by up to mp_bend.
a1_gap(T,P,R,C)   :- step(T), a1 = 1, rotation_candidate(T,P,R), k(T,K),
                     gap(T,I,G), gap(P,(I+R)\K,H),
                     C = 180 - |(|G-H|) - 180|, C > head_tol.
a1_differs(T,P,R) :- step(T), a1_gap(T,P,R,_), not mp_bend_on.
a1_differs(T,P,R) :- step(T), a1_gap(T,P,R,C), mp_bend_on, C > mp_bend.

% may_be(T,P,R): A1 (and A7 against P itself, see metrical.lp) allow it.
% (and A5 against the visit T came from: at its place the travel would be a
% segment from a place to itself; misperception off, where every travel is
% one.  Part of the pruning before the choice that -c retrace=0 turns off,
% so tests/test_retrace.py compares maps with and without it.)
may_be(T,P,R) :- step(T), a1_may(T,P,R), not a2_own(T,P,R), not a2_cut(T,P,R).
a1_may(T,P,R) :- step(T), rotation_candidate(T,P,R),
                 not a1_differs(T,P,R), not a7_differs(T,P,R), not a5_self(T,P).
a5_self(T,V) :- step(T), retrace = 1, a5 = 1, misperception = 0, arr(T,V,_,_).

% -----------------------------------------------------------------------------
% A2 own travels (a2_own, -c a2_own=1, the default; same maps): A2 and A3
% against the travels of P's own first visit, before the choice.  Visit T
% at P under R arrives on P's dstate E = (J+R) mod K (T came on J from V).
%   (i)  P itself arrived on E (from VP): both implied observations (A3)
%        leave (P, rev E), so A2 puts V and VP at one place, and (A6) the
%        two travels are on one segment;
%   (ii) P was left along rev E (towards U < T): T's implied observation
%        and U's arrival leave one node, so V and U are at one place, and
%        (A6) the two travels are on one segment.
% When no place and rotations known before any choice (a1_may: what A1,
% A7 and A5 leave) put V's rev I and the other visit's dstate on one node,
% or the two lengths clash, no candidate map has T at P under R: the
% rotation is no may_be.  Without the rule clasp finds each of these by a
% conflict after choosing it; on the 14x14 office 53 % of the may_be atoms
% go (4,692 to 2,212) and 132 visits instead of 76 are new places as facts.
% A1 maps T's reverse pairs onto P's, so T's rev J lands on P's rev E.
% Only with A1, A2, A3 on and misperception off (travels may then be
% misread).  Every atom is of step T and uses atoms of earlier visits only
% (U < T; a1_may of the visits before T), so it runs
% online as single-shot (tests/test_a2_own.py: the same candidate maps).
% -----------------------------------------------------------------------------
#const a2_own = 1.  % [0..1] A2 and A3 against P's own travels before the choice (local.lp): 1 on, 0 off (same maps)
a2_own_on :- a2_own = 1, a1 = 1, a2 = 1, a3 = 1, misperception = 0.
a2_onto(T,P,R,E) :- step(T), a2_own_on, rotation_candidate(T,P,R), not a1_differs(T,P,R),
                    arr(T,_,_,J), k(T,K), E = (J+R)\K.
% a2_with(T,P,R,W,X,IX): T's source V must be at X's place, T's dstate
% rev I (V left on I) the node of X's dstate IX; W's travel and T's are on
% one segment.  (i) W = P, X its source VP, IX = rev IP (VP left on IP);
% (ii) W = X = U, IX the dstate U arrived on.
a2_with(T,P,R,P,VP,IX) :- step(T), a2_onto(T,P,R,E), arr(P,VP,IP,E), rev(VP,IP,IX).
a2_with(T,P,R,U,U,IX)  :- step(T), a2_onto(T,P,R,E), rev(P,E,D), arr(U,P,D,IX), U < T.
% a2_pos(X,Q,S): X may be at Q under S (a1_may: the rotations A1, A7 and A5
% leave before this rule; X's own place for a free X).  V and X meet when
% some place has both, with rev I and IX on one of its dstates.
a2_pos(X,X,0) :- step(X), visit(X), not retraced(X).
a2_pos(X,Q,S) :- step(X), a1_may(X,Q,S).
a2_meets(T,P,R,W) :- step(T), a2_with(T,P,R,W,X,IX), arr(T,V,I,_), rev(V,I,IV), k(V,K),
                     a2_pos(V,Q,S), a2_pos(X,Q,S2), (IV+S)\K = (IX+S2)\K.
a2_own(T,P,R) :- step(T), a2_with(T,P,R,W,_,_), not a2_meets(T,P,R,W).
% (A6's test of metrical.lp on the lengths as given: misperception is off.)
a2_own(T,P,R) :- step(T), a6 = 1, a2_with(T,P,R,W,_,_), tlen(T,L), tlen(W,M),
                 |L-M| > len_abs, |L-M| * 200 > len_rel * (L + M + |L-M|).


% -----------------------------------------------------------------------------
% A2 next travels (a2_next, -c a2_next=1, the default; same maps): a2_own's
% test on the travels that come after T.  T left on I2 towards W (W came on
% JW); T at P under R leaves P's dstate D = (I2+R) mod K.
%   (iii) a visit X left P along D: both observations leave node (P,D), so
%         A2 puts W and X at one place with JW and X's arrival dstate on one
%         node, and (A6) the two travels are on one segment;
%   (iv)  P arrived on rev D (from VP, left on IP): P's implied observation
%         (A3) leaves (P,D) and arrives on VP's rev IP, so W is at VP's
%         place with JW on that node, and (A6) W's travel and P's are on one
%         segment;
%   (ii') a2_own's case (ii) with P's successor U after T: T's source V is
%         at U's place, V's rev I on U's arrival node, and (A6) T's travel
%         and U's are on one segment.
% a2_after(S,T,P,R,A,IA,X,IX,L,M): if T is at P under R, A's dstate IA and
% X's dstate IX are on one node and travels L and M on one segment; S is the
% step that grounds it (W, or U in (ii')), the latest visit its facts need.
% As in a2_own the places and rotations are a1_may's (what A1, A7 and A5
% leave), so no may_be depends on itself.  Single-shot the rotations found
% are no may_be (a2_cut); online step T grounds before its successors exist,
% so step S forbids them instead (the constraint below, which clasp applies
% before any choice).  The rule is implied by A2, A3 and A6, so both change
% the ground program only.  On the 14x14 office the may_be atoms go from
% 2,212 to 1,163 (tests/test_a2_next.py: the same candidate maps).
% -----------------------------------------------------------------------------
#const a2_next = 1.  % [0..1] A2 and A3 against the travels after T before the choice (local.lp): 1 on, 0 off (same maps)
a2_next_on :- a2_next = 1, a2_own_on.
a2_leaves(W,T,P,R,D) :- step(W), a2_next_on, arr(W,T,I2,_), rotation_candidate(T,P,R),
                        not a1_differs(T,P,R), k(T,K), D = (I2+R)\K.
a2_after(W,T,P,R,W,JW,X,JX,W,X)  :- step(W), a2_leaves(W,T,P,R,D), arr(W,_,_,JW),
                                    arr(X,P,D,JX), X != W.                        % (iii)
a2_after(W,T,P,R,W,JW,VP,IX,W,P) :- step(W), a2_leaves(W,T,P,R,D), arr(W,_,_,JW),
                                    rev(P,D,E), arr(P,VP,IP,E), rev(VP,IP,IX).    % (iv)
a2_after(U,T,P,R,V,IV,U,IX,T,U)  :- step(U), a2_next_on, arr(U,P,D,IX), rev(P,E,D),
                                    a2_onto(T,P,R,E), T < U, arr(T,V,I,_), rev(V,I,IV). % (ii')
a2_after_meets(S,T,P,R,A,X) :- step(S), a2_after(S,T,P,R,A,IA,X,IX,_,_), k(A,K),
                               a2_pos(A,Q,S1), a2_pos(X,Q,S2), (IA+S1)\K = (IX+S2)\K.
a2_next(S,T,P,R) :- step(S), a2_after(S,T,P,R,A,_,X,_,_,_), not a2_after_meets(S,T,P,R,A,X).
a2_next(S,T,P,R) :- step(S), a6 = 1, a2_after(S,T,P,R,_,_,_,_,L,M), tlen(L,LL), tlen(M,MM),
                    |LL-MM| > len_abs, |LL-MM| * 200 > len_rel * (LL + MM + |LL-MM|).
a2_cut(T,P,R) :- a2_next(_,T,P,R).
:- step(S), a2_next(S,T,P,R), at_place(T,P,R).
