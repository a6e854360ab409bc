% =============================================================================
% misperception.lp -- perception errors abduced with the map (SPEC section 7;
% extension M, docs/SPEC-extensions.md).
%
% A real sensor misreads places.  With `-c misperception=1` a candidate map
% may also say which observations were wrong, choosing among seven kinds:
%
%   M1 law(I)        visit T misread the control law of its dstate I
%   M2 unseen(D)     T did not see its place's fragment through the place's
%                    dstate D (a branch behind a 180-degree laser)
%   M3 spurious(I)   T's fragment through its dstate I is not there (a door
%                    or a niche read as a corridor)
%   M4 phantom       T is no place (clutter in the middle of a corridor):
%                    the travels into and out of it are one travel
%   M5 departure(I)  the travel leaving T left along T's dstate I, not the
%                    dstate the facts say
%   M6 arrival(J)    the travel arriving at T arrived on T's dstate J
%   M7 passed        the travel arriving at T passed a place perception did
%                    not report: it joins no two places (the last resort)
%
% Every item is one `mp(T,X)` atom of the step T it belongs to (for M5 the
% step of the travel's arrival), shown as misperceived(V,X), V the visit
% whose reading was wrong.
%
% Priority (preference below): fewest misperceptions FIRST (priority 4;
% each item costs 1, a phantom place 2, a passed place 3),
% then the SPEC's fewest places (2) and fewest paths (1).  So whenever a
% map explains the facts as read, the preferred map is the SPEC's, with no
% misperception; only when none does, the fewest errors are abduced, and
% places and paths decide among the explanations with that many errors.
% (Below places, calling two different stars one place would always pay.)
%
% Switch: the constant `misperception` (ssh.lp), 0 = off (default: with it
% off every answer of SPEC section 2 is unchanged; all rules here are empty
% and the hooks in causal.lp, local.lp, topology.lp and metrical.lp read as
% the SPEC's axioms), 1 = on.  With it on an answer set is a map together
% with its explanation: two answer sets may share place/2 and rotation/2.
% With it on some map always exists (every travel passed, every visit a
% new place), so the online driver never splits a trace.
%
% Switch `mp_laws` (default 0, off): with `-c mp_laws=1` and misperception
% 0, kinds M1 and M1b hold only at the visits named by `mp_open(T)` facts
% (block M1o below; the one-robot explorer's re-read before a trace split).
%
% A place's star is the star of its first visit (it names the place).  A
% misaligned visit (M2, M3) keeps place/2 and rotation/2, its rotation R
% counted in the star without the missing or extra fragment, and its
% headings are compared (A7) with the place's first visit only.
% =============================================================================

% Fragments: mp_frag(V,F,F2) V's fragment of dstates F < F2 (reverses);
% mp_in_frag(V,F,I) dstate I lies on it; mp_rank(V,F,D,N) without that
% fragment, dstate D is the N-th of V's star (clockwise order kept).
mp_on :- misperception = 1.
mp_on :- misperception = 2.
mp_travelable(midline).  mp_travelable(leftwall).  mp_travelable(rightwall).
mp_terminal(deadend).  mp_terminal(none).
mp_same_class(L,M) :- mp_travelable(L), mp_travelable(M).
mp_same_class(L,M) :- mp_terminal(L), mp_terminal(M).
mp_frag(V,F,F2)   :- step(V), mp_on, rev(V,F,F2), F < F2.
mp_in_frag(V,F,F) :- step(V), mp_frag(V,F,_).
mp_in_frag(V,F,I) :- step(V), mp_frag(V,F,I).
mp_rank(V,F,D,N)  :- step(V), mp_frag(V,F,F2), law(V,D,_), D != F, D != F2, k(V,K),
                     N = D - (D-F+K-1)/K - (D-F2+K-1)/K.

% -----------------------------------------------------------------------------
% M1 misread law: T is at P under a rotation A1 allows but for control laws
% (local.lp's a1_law) that differ within their class: midline, leftwall and
% rightwall (a corridor of borderline width), or deadend and none.  Each
% dstate whose law differs is one misperception.  (Travelable against
% terminal is not a misread law: it would let any two stars of a grid world
% be one place, and it is what M2/M3 say at the level of whole fragments.)
% -----------------------------------------------------------------------------
mp(T,law(I))    :- step(T), at_place(T,P,R), P < T, a1_law(T,P,R,I), not mp_star(T),
                   k(T,K), law(T,I,L), law(P,(I+R)\K,M), mp_same_class(L,M).

% M1b misread branch (misperception=2 only): a law misread across the
% classes, travelable where the place's dstate is terminal or the reverse:
% one end of a fragment, a branch behind the laser or a door read as one.
% Real perception's terminal laws are the least reliable reading, but with
% this kind any two stars of equal size may be one place at a cost, so the
% ground program of the ACES route grows about four times (133,000 to
% 586,000 rules on the command line).
mp(T,branch(I)) :- step(T), at_place(T,P,R), P < T, a1_law(T,P,R,I), not mp_star(T),
                   k(T,K), law(T,I,L), law(P,(I+R)\K,M), not mp_same_class(L,M).

% -----------------------------------------------------------------------------
% M1o misread laws at named visits only (switch mp_laws=1, with misperception
% 0; issue 13).  The one-robot explorer's stars are right almost always, but
% a corridor's law at a place is now and then read `none` where its other
% visits read `midline`: A1 then keeps that visit from its place, A2/A3
% soon leave no map, and the explorer would split its own trace.  Instead
% the online driver names the latest visits mp_open(T) (facts, ground with
% the visit: bridge/abduce/online.py reread_laws) and M1 and M1b hold for
% them alone: an open visit may be at a place whose star differs from its
% own in control laws only, each such law one item law(I) or branch(I) at
% misperception's cost (preference below: fewest items first).  Every other
% kind stays off and the other visits keep A1 as the SPEC has it, so with
% no mp_open facts every answer is the SPEC's.  A place's star stays that
% of its first visit: an open visit is compared with it (local.lp's
% a1_differs yields to mp_law_open), and its candidates are every earlier
% nameable visit of its star's size, not only of its signature.
% -----------------------------------------------------------------------------
#defined mp_open/1.
mp_law_open(T)    :- step(T), mp_laws = 1, misperception = 0, a1 = 1, mp_open(T).
cand_key(T,k(K))  :- step(T), mp_law_open(T), k(T,K).
nameable(P,k(K))  :- step(P), mp_laws = 1, misperception = 0, a1 = 1, k(P,K), not retraced(P).
rotation_candidate(T,P,R) :- step(T), mp_law_open(T), retraced(T,X,_), name_of(X,P),
                             k(T,K), k(P,K), R = 0..K-1.

% -----------------------------------------------------------------------------
% M2 unseen fragment: T's star is P's without P's fragment F (K_T = K_P - 2).
% mp_unseen_node(T,P,F,R,I,D): T's dstate I is P's dstate D, the
% ((I+R) mod K_T)-th of P's others.  A1 on what is seen: laws, reverse pairs
% and radial angles agree, and A7 against P itself (same trace).
% -----------------------------------------------------------------------------
mp_unseen_node(T,P,F,R,I,D) :- step(T), k(T,KT), k(P,KP), KP = KT+2, P < T,
                               mp_frag(P,F,_), R = 0..KT-1, law(T,I,_), mp_rank(P,F,D,(I+R)\KT).
mp_unseen_bad(T,P,F,R) :- step(T), mp_unseen_node(T,P,F,R,I,D), law(T,I,L), not law(P,D,L).
mp_unseen_bad(T,P,F,R) :- step(T), mp_unseen_node(T,P,F,R,I,D), rev(T,I,J),
                          mp_unseen_node(T,P,F,R,J,E), not rev(P,D,E).
mp_unseen_bad(T,P,F,R) :- step(T), mp_unseen_node(T,P,F,R,I,D), k(T,K),
                          mp_unseen_node(T,P,F,R,(I+1)\K,D2), gap(T,I,G), hd(P,D,A), hd(P,D2,B),
                          H = (A-B+360)\360, 180 - |(|G-H|) - 180| > head_tol.
mp_unseen_bad(T,P,F,R) :- step(T), a7 = 1, same_trace(T,P,N), mp_unseen_node(T,P,F,R,I,D),
                          hd(T,I,A), hd(P,D,B), C = 180 - |(|A-B|) - 180|,
                          C > head_tol, (C-head_tol)*(C-head_tol) > head_drift*head_drift*N.
mp_option(T,unseen(P,F,R)) :- step(T), mp_unseen_node(T,P,F,R,_,_), not mp_unseen_bad(T,P,F,R).

node(T,I,P,D)   :- step(T), mp_choice(T,unseen(P,F,R)), mp_unseen_node(T,P,F,R,I,D).
at_place(T,P,R) :- step(T), mp_choice(T,unseen(P,_,R)).
mp_star(T)      :- step(T), mp_choice(T,unseen(_,_,_)).
mp(T,unseen(F)) :- step(T), mp_choice(T,unseen(_,F,_)).
% mp_node(T,I,P,D): the dstates of a visit aligned by a fragment (M2, M3),
% for the library, which otherwise reads them off rotation/2.
mp_node(T,I,P,D) :- step(T), mp_star(T), node(T,I,P,D).

% -----------------------------------------------------------------------------
% M3 spurious fragment: T's star without its own fragment G is P's
% (K_T = K_P + 2).  mp_spur_node(T,P,G,R,I,D): T's dstate I, the N-th of
% T's others, is P's dstate (N+R) mod K_P.  The same A1 and A7 checks; no
% travel leaves or arrives along a spurious fragment (the robot used it).
% -----------------------------------------------------------------------------
mp_spur_node(T,P,G,R,I,D) :- step(T), k(T,KT), k(P,KP), KT = KP+2, P < T,
                             mp_frag(T,G,_), R = 0..KP-1, mp_rank(T,G,I,N), D = (N+R)\KP.
mp_spur_bad(T,P,G,R) :- step(T), mp_spur_node(T,P,G,R,I,D), law(T,I,L), not law(P,D,L).
mp_spur_bad(T,P,G,R) :- step(T), mp_spur_node(T,P,G,R,I,D), rev(T,I,J),
                        mp_spur_node(T,P,G,R,J,E), not rev(P,D,E).
mp_spur_bad(T,P,G,R) :- step(T), mp_spur_node(T,P,G,R,I,D), k(P,K),
                        mp_spur_node(T,P,G,R,I2,(D+1)\K), hd(T,I,A), hd(T,I2,B), gap(P,D,H),
                        G2 = (A-B+360)\360, 180 - |(|G2-H|) - 180| > head_tol.
mp_spur_bad(T,P,G,R) :- step(T), a7 = 1, same_trace(T,P,N), mp_spur_node(T,P,G,R,I,D),
                        hd(T,I,A), hd(P,D,B), C = 180 - |(|A-B|) - 180|,
                        C > head_tol, (C-head_tol)*(C-head_tol) > head_drift*head_drift*N.
mp_option(T,spurious(P,G,R)) :- step(T), mp_spur_node(T,P,G,R,_,_), not mp_spur_bad(T,P,G,R).

node(T,I,P,D)      :- step(T), mp_choice(T,spurious(P,G,R)), mp_spur_node(T,P,G,R,I,D).
at_place(T,P,R)    :- step(T), mp_choice(T,spurious(P,_,R)).
mp_star(T)         :- step(T), mp_choice(T,spurious(_,_,_)).
mp(T,spurious(G))  :- step(T), mp_choice(T,spurious(_,G,_)).
mp_spurious(T,I)   :- step(T), mp_choice(T,spurious(_,G,_)), mp_in_frag(T,G,I).
:- step(T), came_by(T,J), mp_spurious(T,J).
:- step(T), left_by(T,V,I), mp_spurious(V,I).

% -----------------------------------------------------------------------------
% M4 phantom place: T, which a travel arrives at, is no place.  The robot
% went straight on through it (it left along the dstate it arrived facing),
% so the travel into T and the travel out of it are one travel, from the
% place before T (left_by) with the sum of their lengths (map_len).  The
% visit before a phantom is a place (no two phantoms in a row: the joined
% travel would start anywhere, and grounding grows with the chain).  A
% phantom with no travel out yet (the latest visit online) is pending.
% -----------------------------------------------------------------------------
mp_option(T,phantom) :- step(T), mp_on, arrived(T).
mp_phantom(T)        :- step(T), mp_choice(T,phantom).
mp(T,phantom)        :- step(T), mp_phantom(T).
left_by(T,U,I)       :- step(T), arr(T,V,_,_), mp_phantom(V), mp_left(V,U,I).
:- step(T), mp_phantom(T), arr(T,V,_,_), mp_phantom(V).
map_len(T,L+M)       :- step(T), tlen(T,L), arr(T,V,_,_), mp_phantom(V), tlen(V,M).
:- step(T), arr(T,V,I,_), mp_phantom(V), arr(V,_,_,J), I != J.

% -----------------------------------------------------------------------------
% M5 misread departure: the travel arriving at T left its source V along
% another travelable dstate I2 of V.  M6 misread arrival: it arrived on
% another dstate J2 of T, one the robot could have come in by (its reverse
% travelable).  A dstate is misread only for one within mp_turn degrees of
% it (headings of the same visit): perception picks the dstate nearest to
% the robot's heading, so the true one is a close neighbour (and the
% alternatives of every travel would multiply the grounding).  Neither is
% read at a phantom place (there is no dstate).
% -----------------------------------------------------------------------------
mp_near(V,I,I2) :- step(V), mp_on, hd(V,I,A), hd(V,I2,B), I != I2,
                   180 - |(|A-B|) - 180| <= mp_turn.
{ mp_depart(T,I2) : arr(T,V,I,_), mp_near(V,I,I2), law(V,I2,L), mp_travelable(L) } 1
    :- step(T), mp_on, arrived(T).
{ mp_arrive(T,J2) : arr(T,_,_,J), mp_near(T,J,J2), rev(T,J2,J3), law(T,J3,L), mp_travelable(L) } 1
    :- step(T), mp_on, arrived(T).
left_by(T,V,I) :- step(T), mp_depart(T,I), arr(T,V,_,_).
% mp_left(T,V,I): the travel arriving at T left V along I (read or misread),
% whether or not V is a phantom (for the travel joined through T, M4).
mp_left(T,V,I) :- step(T), mp_on, arr(T,V,I,_), not mp_depart(T,_).
mp_left(T,V,I) :- step(T), mp_depart(T,I), arr(T,V,_,_).
came_by(T,J)   :- step(T), mp_arrive(T,J).
mp(T,departure(V,I)) :- step(T), mp_depart(T,I), arr(T,V,_,_).
mp(T,arrival(J))     :- step(T), mp_arrive(T,J).
:- step(T), mp_depart(T,_), arr(T,V,_,_), mp_phantom(V).
:- step(T), mp_arrive(T,_), mp_phantom(T).

% -----------------------------------------------------------------------------
% M7 passed place (the last resort): the travel arriving at T passed through
% a place perception did not report (a junction or a corner crossed without
% a visit, or a dead end turned back from before the place it leads to), so
% it really went V -> X -> T.  The unseen place X and the two segments
% through it are unknown: the travel joins no two places, it makes no
% observation (causal.lp: no left_by, no came_by), no segment and no A6
% length.  Unlike a trace split it keeps the trace: T's headings stay in the
% frame of the visits before it (A7) and the distances along the trace
% count every travel.  Any contradiction can be explained by dropping
% travels, so this kind costs more than any other (priority below).  It is
% not combined with a phantom at either end nor with a misread dstate of
% the same travel (those read the travel's ends, which it ignores).
% -----------------------------------------------------------------------------
% mp_closed(T), an external (false unless set, so free on the command line
% and single-shot), rules it out: the online driver keeps M7 a last resort
% by closing each new travel and opening the latest ones only when no map
% explains the visits (bridge/abduce/online.py).
#external mp_closed(T) : step(T), mp_on, arrived(T).
{ mp_passed(T) } :- step(T), mp_on, arrived(T), not mp_closed(T).
mp(T,passed)     :- step(T), mp_passed(T).
:- step(T), mp_passed(T), mp_phantom(T).
:- step(T), mp_passed(T), arr(T,V,_,_), mp_phantom(V).
:- step(T), mp_passed(T), mp_depart(T,_).
:- step(T), mp_passed(T), mp_arrive(T,_).
:- step(T), mp_passed(T), arr(T,_,_,J), mp_spurious(T,J).
:- step(T), mp_passed(T), arr(T,V,I,_), mp_spurious(V,I).

% -----------------------------------------------------------------------------
% Preference: fewest misperceptions first, above every other priority of
% the encoding (places 2, paths 1, appearance 0 and its repair mode 3).
% Each item costs 1, a phantom place 2: it discards a whole star and joins
% two travels, and at the latest visit online it would otherwise explain
% any contradiction as cheaply as the one misread item that is there.  A
% passed place (M7) costs 3, more than any other kind: it discards every
% constraint of a travel, and enough of them explain anything.
% -----------------------------------------------------------------------------
#minimize { 1@4,T,X : mp(T,X), step(T) ; 1@4,T,phantom_star : mp(T,phantom), step(T) ;
            2@4,T,passed_travel : mp(T,passed), step(T) }.

% Shown: misperceived(V,X), V the visit whose reading was wrong.
mp_moved(T,departure(V,I))   :- step(T), mp(T,departure(V,I)).
misperceived(T,X)            :- step(T), mp(T,X), not mp_moved(T,X).
misperceived(V,departure(I)) :- step(T), mp_moved(T,departure(V,I)).
#show misperceived/2.

% -----------------------------------------------------------------------------
% M1g bent star (issue 11, session 11; on when mp_bend > head_tol, with
% misperception on): T is at P under a rotation A1 allows but for radial
% angles (local.lp's a1_gap) that differ by more than head_tol and at most
% mp_bend degrees: perception read one or more of T's dstates pointing
% elsewhere than P's (a branch seen through a different door of a wide
% junction, a wide place's star read from another spot).  One item per visit
% (misperceived(T,bent)), whatever the number of radial angles off: one
% misread arm moves two of them.  Laws and reverse pairs must still agree
% (M1 reads laws within their class), and A7 still compares every heading of
% T with the place's other visits in its trace (metrical.lp: T is no
% mp_star), so in one trace a bent dstate must still point within A7's
% drift-grown tolerance of the place's.  Off (mp_bend = 0, the default, or
% any value up to head_tol): local.lp rules every such rotation out, as A1
% says, and no atom of this block is derived.
% -----------------------------------------------------------------------------
#const mp_bend = 0.  % [0..180] degrees: M1g, a radial angle may differ this much at one item (0: off)
mp_bend_on :- mp_on, mp_bend > head_tol.
mp(T,bent) :- step(T), mp_bend_on, at_place(T,P,R), P < T, a1_gap(T,P,R,_), not mp_star(T).

% -----------------------------------------------------------------------------
% M11 passed beside a revisit its star recognises (issue 11, session 12; on
% when mp_beside < 3, with misperception and positions on).  On the real
% logs a revisit T whose star agrees with its place's first visit P as read
% (A1 and A7 with no misperceived item: no law misread in its class, no bent
% arm, no fragment) often stays a new place because its neighbours are kept
% apart too (their stars disagree): A2/A3 then send one dstate of the place
% to two places, and only a travel next to the revisit passing a place
% unseen (M7, cost 3) lets the merge be, dearer than what the map without it
% pays (docs/results/real-logs.md, "Issue 11, session 11", the preference
% class).  As P6 does beside a revisit the scans confirm, M11 lets the
% travel into T and the travel out of T cost mp_beside instead of 3 when T
% is at P as read: the star is the evidence that bounds the merge, and
% perception misses a place on about half the passes, most likely next to
% the places it then fails to recognise.  Each passed travel still costs at
% least 1 at priority 4, so a merge is bought only where it saves an item
% elsewhere (a misread arrival, a revisit P2 says was not recognised), never
% by passes alone, and no chain of cheap passes joins every pair of alike
% stars.  Only with positions: P1 keeps such merges within pos_far of
% odometry.  A passed travel P6 discounts (pos_cheap) keeps P6's cost.
% Shown: nothing new (M7's misperceived(V,passed)).  Off (mp_beside = 3, the
% default) or without positions: no atom of this block, every answer as M7's.
% (Only T's own travels: P's were read when P was new, and passing them too
% would give every such merge two equal maps.)  mp_cheap(X,T): the travel
% arriving at X passes beside revisit T (X = T, or X after T, ground at X);
% the tuple (X,passed_beside) counts a travel once, beside one revisit or two.
% -----------------------------------------------------------------------------
#const mp_beside = 3.  % [1..3] M11: a passed travel (M7) beside a revisit that agrees as read costs this (3: as M7, off)
mp_beside_on :- mp_on, pos_on, mp_beside < 3.
mp_known(T,P) :- step(T), mp_beside_on, at_place(T,P,R), P < T, not mp_star(T),
                 not a1_law(T,P,R,_), not a1_gap(T,P,R,_), position(T,_,_), position(P,_,_).
mp_cheap(T,T) :- step(T), mp_known(T,_), mp(T,passed), not pos_cheap(T).
mp_cheap(X,T) :- step(X), arr(X,T,_,_), mp_known(T,_), mp(X,passed), not pos_cheap(X).
#minimize { mp_beside-3@4,X,passed_beside : mp_cheap(X,_), step(X) }.
