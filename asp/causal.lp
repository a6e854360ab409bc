% =============================================================================
% causal.lp -- the map choice, A2 determinism, A3 reversibility.
%
% The only choice of a candidate map: each visit T is a new place (named T,
% rotation 0) or is at the place of an earlier visit P, under a rotation R
% that A1 allows.  Everything else is derived, so each answer set is exactly
% one candidate map (SPEC section 2).
% =============================================================================

% Hooks of misperception.lp (kinds M2-M6; empty when it is off or left out):
% mp_option(T,C) other explanations of visit T the choice may take,
% mp_star(T) T's star is aligned with its place's by a missing or an extra
% fragment (node/4 then comes from misperception.lp), mp_phantom(T) T is no
% place, mp_depart(T,_) / mp_arrive(T,_) the travel arriving at T was misread,
% mp_passed(T) the travel arriving at T passed a place unseen (kind M7: it
% joins no two places, so it makes no observation).
#defined mp_option/2.  #defined mp_star/1.  #defined mp_phantom/1.
#defined mp_depart/2.  #defined mp_arrive/2.  #defined mp_passed/1.

1 { at_place(T,T,0) ; at_place(T,P,R) : may_be(T,P,R) ;
    mp_choice(T,C) : mp_option(T,C) } 1 :- step(T), visit(T), not retraced(T), has_option(T).
% A visit with nothing else to be is a new place as a fact (the grounder then
% simplifies what follows from it; the choice would force the same atom).
has_option(T) :- step(T), may_be(T,_,_).
has_option(T) :- step(T), mp_option(T,_).
at_place(T,T,0) :- step(T), visit(T), not retraced(T), not has_option(T).
new_place(T) :- step(T), at_place(T,T,0).

% -----------------------------------------------------------------------------
% Retraced visits: a consequence of A2 and A3 taken before the choice.
%
% A visit W that arrived from V (left V along I, came on J) has, by A3, the
% implied observation "leaving W's place along rev J arrives at V's place on
% rev I".  When the robot leaves W back along rev J (a turn-back), A2 puts
% the next visit T at V's place, at the node of V's rev I: in every
% candidate map, whatever the places are.  The same holds when W is itself
% retraced onto a visit W2 (same place, W's dstate I is W2's (I+O) mod K)
% and leaves along the dstate that is W2's way back: T is at the place of
% the visit W2 came from.  So a robot going back the way it came, even over
% many visits, makes no choice: retraced(T,X,O) says T is at X's place and
% T's dstate I is X's (I+O) mod K (one X per visit: a turn-back, else the
% retrace of the visit before).  T's place then follows from X's, a
% retraced visit names no place, and no visit chooses it as a candidate
% (local.lp): a corridor driven back and forth has two free visits however
% long the drive.  Without the rule the same maps remain (A2 and A3 force
% them), so it changes the ground size, not the answers
% (tests/test_retrace.py); off with -c retrace=0, and off whenever A2 or A3
% is off or misperception is on (travels may then be misread).
% -----------------------------------------------------------------------------
by_retrace :- retrace = 1, a2 = 1, a3 = 1, misperception = 0.
% retrace_via(T,X,O,U,S): T is retraced onto X with offset O, and its
% observed travel (T,0) runs as observation (U,S) of an earlier visit U
% (the A2 witness below).
turn_back(T,V,O) :- step(T), by_retrace, arr(T,W,I,J), arr(W,V,I2,J2), rev(W,J2,I),
                    rev(V,I2,I3), k(T,K), O = (I3-J+K)\K.
turn_back(T)     :- step(T), turn_back(T,_,_).
retrace_via(T,V,O,W,1) :- step(T), turn_back(T,V,O), arr(T,W,_,_).
retrace_via(T,X,O,W2,1) :- step(T), arr(T,W,I,J), not turn_back(T), retraced(W,W2,OW), k(W,K),
                    arr(W2,X,I2,J2), rev(W2,J2,(I+OW)\K), rev(X,I2,I3), k(T,KT),
                    O = (I3-J+KT)\KT.
retrace_via(T,Y,O,Y,0) :- step(T), by_retrace, arr(T,W,I,J), not turn_back(T), retraced(W,W2,OW),
                    k(W,K), arr(Y,W2,(I+OW)\K,J2), k(T,KT), O = (J2-J+KT)\KT.
retraced(T,X,O)  :- step(T), retrace_via(T,X,O,_,_).
retraced(T) :- step(T), retraced(T,_,_).
at_place(T,P,(S+O)\K) :- step(T), retraced(T,X,O), at_place(X,P,S), k(T,K).
:- step(T), retraced(T), at_place(T,P,R), not may_be(T,P,R).
:- step(T), at_place(T,P,_), P < T, not new_place(P).

% node(T,I,P,D): dstate I of visit T is dstate D of its place P.
node(T,I,P,D) :- step(T), at_place(T,P,R), k(T,K), law(T,I,_), D = (I+R)\K, not mp_star(T).

% An observation is one directed travel between place nodes: the travel
% arriving at T is observation (T,0), from src to dst.  left_by(T,V,I): it
% left visit V along I; came_by(T,J): it arrived on T's dstate J (as the
% facts say, unless misperception.lp judges them misread).
left_by(T,V,I) :- step(T), arr(T,V,I,_), not mp_depart(T,_), not mp_phantom(V), not mp_passed(T).
came_by(T,J)   :- step(T), arr(T,_,_,J), not mp_arrive(T,_), not mp_passed(T).
src(T,0,P,D) :- step(T), left_by(T,V,I), node(V,I,P,D), not mp_phantom(T).
dst(T,0,Q,E) :- step(T), came_by(T,J), node(T,J,Q,E).

% -----------------------------------------------------------------------------
% A3 reversibility: if leaving (P,D) arrives at (Q,E), then leaving
% (Q, reverse E) arrives at (P, reverse D).  Encoded as a second, implied
% observation (T,1) of each travel, which A2 below treats like an observed
% one; together with A2 this also means that no two different departures
% arrive at the same (Q,E).
% -----------------------------------------------------------------------------
src(T,1,Q,E) :- step(T), a3 = 1, came_by(T,J), rev(T,J,J2), node(T,J2,Q,E).
dst(T,1,P,D) :- step(T), a3 = 1, left_by(T,V,I), rev(V,I,I2), node(V,I2,P,D), not mp_phantom(T).

% -----------------------------------------------------------------------------
% A2 determinism: leaving place P along dstate D always arrives at the same
% place Q on the same dstate E.  Observations are ordered by 2*step+direction;
% each new observation is compared with every earlier one (and the implied
% observation of a travel with its observed one).
% -----------------------------------------------------------------------------
%
% Two encodings of the same axiom (as for A5), chosen place by place.
% Pairs: each new observation against every earlier one from the same
% node, same_src/4, which A6 and the count of new segments (topology.lp)
% also use.  On a corridor driven back and forth every visit may leave one
% of two places: the pairs grow with the square of the visits there.  So a
% busy place (a2_busy: at least a2_bits_from visits may be at it) uses node
% bits instead: all observations from one node arrive at one node exactly
% when they agree on every bit of the arrival node's value (topology.lp's
% c5_value).  a2_one(T,X,L): bit L of observation (T,X)'s arrival is 1;
% a2_out(P,D,L): some observation from (P,D) has it, so all must.  Ground
% size bits x src.  Bits need A3 on and misperception off, and are
% single-shot only (a2_pairs = 1, the online abducer: a2_out gathers
% observations of many steps); elsewhere every place uses pairs.
% -----------------------------------------------------------------------------
a2_by_bits :- a2 = 1, a2_pairs = 0, a3 = 1, misperception = 0.
a2_busy(P) :- a2_by_bits, name_of(P,P), a2_bits_from <= #count{ V : name_of(V,P) }.
a2_busy_obs(T,0) :- a2_by_bits, arr(T,V,_,_), name_of(V,P), a2_busy(P).
a2_busy_obs(T,1) :- a2_by_bits, arr(T,_,_,_), name_of(T,P), a2_busy(P).
same_src(T,X,U,Y) :- step(T), src(T,X,P,D), not a2_witnessed(T,X), not a2_busy(P),
                     src(U,Y,P,D), not a2_witnessed(U,Y), 2*U+Y < 2*T+X.
same_dst(T,X,U,Y) :- step(T), same_src(T,X,U,Y), dst(T,X,Q,E), dst(U,Y,Q,E).
:- step(T), a2 = 1, same_src(T,X,U,Y), not same_dst(T,X,U,Y).
a2_one(T,X,L) :- a2_busy_obs(T,X), dst(T,X,Q,E), c5_one(Q,E,L).
a2_out(P,D,L) :- a2_one(T,X,L), src(T,X,P,D), a2_busy(P).
:- a2_busy_obs(T,X), src(T,X,P,D), a2_busy(P), a2_out(P,D,L), not a2_one(T,X,L).
%
% Witnesses: an observation of a retraced visit runs, in every candidate
% map, from the same node as the earlier observation its retrace follows
% (retrace_via above), and to the same node: a2_witness(T,X,U,Y).  For
% the observed travel (T,0) this follows from the rotations the retrace
% derives; for the implied one (T,1) also from A1, which maps reverses
% onto reverses (with A1 off (T,1) has no witness).  A witnessed
% observation is checked against its witness alone, and is left out of
% every pair: when each observation from a node that has a witness arrives
% where its witness does, and the others (the roots) agree pairwise, all
% agree.  So the pairs are only between roots, and a corridor driven back
% and forth, where every visit after the first two is retraced, grounds a
% constant number of atoms per visit instead of one pair per earlier visit
% of its place.  -c a2_witness=0: pairs between every two observations
% (tests/test_witness.py: the same candidate maps, single-shot and online).
a2_witness(T,0,U,S)   :- step(T), a2_witness = 1, retrace_via(T,_,_,U,S), U < T.
a2_witness(T,1,U,1-S) :- step(T), a2_witness = 1, a1 = 1, retrace_via(T,_,_,U,S), U < T.
a2_witnessed(T,X)     :- step(T), a2_witness(T,X,_,_).
:- step(T), a2_witness(T,X,U,Y), dst(T,X,Q,E), not dst(U,Y,Q,E).
