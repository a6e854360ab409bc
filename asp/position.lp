% =============================================================================
% position.lp -- P1-P7: where the visits were, SSH's metrical layer as
% evidence for recognising places (extension P, docs/SPEC-extensions.md).
%
% Input (extension fact, optional): position(V,X,Y), visit V's position in
% the frame of its trace's odometry, in cm.  travel_length/2 gives the path
% driven between two visits of one trace.  Odometry drifts with the path
% driven: two positions S cm of path apart may be off by pos_drift per mille
% of S.  So, for visits U < T of one trace, D their distance, S the path:
%
%   P1 apart      D > pos_far + pos_drift*S/1000: T and U are not one place
%                 (hard: no place's neighbourhood is that wide, even drifted).
%   P2 revisit    D + pos_drift*S/1000 <= pos_near: wherever odometry may have
%                 drifted, T stood where U did, so T is at U's place.  A map
%                 that puts T elsewhere (a new place, another place, a
%                 phantom) did not recognise a revisit: a misperception
%                 misperceived(T,unrecognised), cost pos_cost at priority 4
%                 (once per visit, whatever number of such U).
%   P3 realigned  (below) T at U's place with its dstates matched by heading.
%
% Why P2: misperception (priority 4) is minimised before places (2), so
% without P2 a new place explains any revisit whose star was misread (by a
% fragment, a law, a departure) at cost 0 and the abducer never merges it.
% With P2, a new place where the robot demonstrably stood before costs
% pos_cost (2: chosen on the develop logs, README "Visit positions"), as much
% as the misread items a merge needs up to that many, and places decide.  A
% revisit needing more stays apart; P1 keeps drift-blind merges of far-apart
% visits out.  The drift allowance confines P2 to
% what odometry supports (short stretches when pos_drift > 0) and makes P1
% tolerant of it.
%
% Switch: the constant `position` (0 = off, default: every rule here is
% empty and every answer of SPEC section 2 is unchanged; also inert without
% position/3 facts), 1 = on.  Every rule is about step T and defines atoms
% of T only, so it runs online on the same Control.
% =============================================================================

#const position = 0.   % [0..1] P1-P3 (extension): 0 off, 1 on (position.lp, docs/SPEC-extensions.md)
#const pos_near = 150. % [0..10000] cm: P2, visits this close (less the drift) are one place
#const pos_far = 400.  % [0..10000] cm: P1, visits further apart (plus the drift) are two places
#const pos_drift = 10. % [0..1000] per mille of the path driven between two visits: odometry's drift
#const pos_cost = 2.   % [1..3] P2: the cost of a revisit not recognised (priority 4, as misperception.lp's items)
#const pos_coincide = 0. % [0..1] P4: 0 off, 1 coincide/2 facts (scans agree as posed) lift P2's drift allowance
#const pos_seen_cost = 2. % [0..6] P4: what a revisit not recognised costs more when the scans coincide (priority 4)
#const pos_pass_cost = 3. % [1..3] P6: what a passed travel (M7) next to a revisit the scans confirm costs (3: as M7, off)
#const pos_nearest = 0. % [0..1] P5: P3 matches dstates 0 every pair within tolerance (session 5), 1 mutual nearest in heading
#const pos_tiebreak = 0. % [0..1] P7: 0 off, 1 of maps equal at every other priority prefer revisits nearest (cm) to an earlier visit of their place (priority -1)

#defined position/3.
#defined coincide/2.
pos_on :- position = 1.

% pos_path(T,C): cm of path driven from the start of T's trace to T.
pos_path(T,0)   :- step(T), pos_on, visit(T), not arrived(T).
pos_path(T,C+L) :- step(T), pos_on, arr(T,V,_,_), pos_path(V,C), tlen(T,L).

% pos_pair(T,U,D2,E): earlier visit U of T's trace, D2 the squared distance
% (cm^2), E the drift allowance (cm).  Coordinates are clipped to 20 km so
% that squares stay below 2^31.
pos_pair(T,U,D2,E) :- step(T), pos_on, position(T,X,Y), position(U,X2,Y2), U < T,
                      start_of(T,S), start_of(U,S), pos_path(T,A), pos_path(U,B),
                      |X-X2| < 30000, |Y-Y2| < 30000,
                      D2 = (X-X2)*(X-X2) + (Y-Y2)*(Y-Y2), E = pos_drift*(A-B)/1000.

% -----------------------------------------------------------------------------
% P1 apart: no one place for visits further apart than pos_far + drift.
% -----------------------------------------------------------------------------
pos_apart(T,U) :- step(T), pos_pair(T,U,D2,E), R = pos_far + E, R < 46000, D2 > R*R.
:- step(T), pos_apart(T,U), at_place(T,P,_), at_place(U,P,_).

% -----------------------------------------------------------------------------
% P2 revisit: T stood within pos_near - drift of U; a map with T not at U's
% place (U a place of the map) did not recognise the revisit.
% -----------------------------------------------------------------------------
pos_close(T,U) :- step(T), pos_pair(T,U,D2,E), R = pos_near - E, R >= 0, D2 <= R*R.

% -----------------------------------------------------------------------------
% P4 coincident scans: perception checked that T's and U's scans agree in the
% log's frame as their poses put them, and that no small shift or turn of one
% fits better (coincide(U,T), U < T: perception/coincide.py).  Then the poses
% did not drift between the two visits, however long the path driven, and
% P2 (so P3) holds for the pair within pos_near without the drift
% allowance, which only assumes the drift a log does not announce.  P1 keeps
% its allowance (perception checked only pairs that stood close).  Off
% (pos_coincide = 0, the default) or without coincide/2 facts: no atom.
% -----------------------------------------------------------------------------
pos_seen(T,U)  :- step(T), pos_on, pos_coincide = 1, coincide(U,T), U < T,
                  pos_pair(T,U,D2,_), D2 <= pos_near*pos_near.
pos_close(T,U) :- step(T), pos_seen(T,U).
#minimize { pos_seen_cost@4,T,unrecognised_seen : mp(T,unrecognised), pos_seen(T,U), at_place(U,P,_),
                                                 not pos_at(T,P), step(T) }.

pos_at(T,P)    :- step(T), pos_on, at_place(T,P,_).
mp(T,unrecognised) :- step(T), pos_close(T,U), at_place(U,P,_), not pos_at(T,P).
% (misperception.lp's #minimize counts 1 for every mp/2 item; this adds the rest.)
#minimize { pos_cost-1@4,T,unrecognised_more : mp(T,unrecognised), step(T) }.

% -----------------------------------------------------------------------------
% P3 realigned star: T is at the place P of a visit U it stood close to
% (P2's pos_close), its dstates matched to U's by heading: in one trace
% headings share odometry's frame (A7), so T's dstate I is U's dstate J when
% they point within A7's tolerance of each other, whatever else the two
% stars read.  Each of T's dstates matched to no place dstate, each of P's
% dstates no dstate of T is matched to, and each matched pair with laws that
% differ is one misperception (misperceived(T,realigned(I)), (T,missed(D)),
% (T,misread(I))).  The matching must be one to one and keep reverse pairs;
% no travel leaves or arrives along an unmatched dstate.  Unlike M1-M3 this
% needs no equal size and no common rotation: it reads the star through
% where the robot stood and which way each fragment points (a door or a
% branch seen on one pass and not on the other, a corridor read as a dead
% end).  T's headings are compared (A7) with U only, through the matching.
% Only with misperception on (it is one of its kinds), and only where A1
% does not already let T be at that place.
% -----------------------------------------------------------------------------
% (N travels apart in one trace, pos_pair's; not same_trace, which input.lp
% grounds only within a7_span, where A7 can bite.)
pos_heads(T,I,U,J,C,N) :- step(T), pos_close(T,U), pos(T,A0), pos(U,B0), N = A0-B0,
                          hd(T,I,A), hd(U,J,B),
                          C = 180 - |(|A-B|) - 180|.
pos_within(T,I,U,J,C) :- step(T), pos_heads(T,I,U,J,C,_), C <= head_tol.
pos_within(T,I,U,J,C) :- step(T), pos_heads(T,I,U,J,C,N), C > head_tol,
                         (C-head_tol)*(C-head_tol) <= head_drift*head_drift*N.
pos_match(T,I,U,J) :- step(T), pos_within(T,I,U,J,_), pos_nearest = 0.

% -----------------------------------------------------------------------------
% P5 nearest matching (pos_nearest = 1): P3 as above matches every pair of
% dstates within the tolerance, and a dstate matched twice makes the
% realignment impossible (the matching must be one to one).  The tolerance
% grows with the travels between the two visits (A7's drift), so far-apart
% visits of one place, a 4-star each, almost always have a dstate within it
% of two others (Intel: 7 of the 14 revisits the map keeps apart, each with a
% clean match a few degrees off beside it), and P3 never applied to them.
% With P5 T's dstate I is U's dstate J only when each is the other's nearest
% in heading among the dstates within the tolerance (ties: the lower index):
% one to one by construction, no choice, and a dstate with no mutual nearest
% is unmatched (one item, as P3 says).  Off (0, the default): P3 as before.
% -----------------------------------------------------------------------------
pos_t_best(T,I,U,M) :- step(T), pos_nearest = 1, pos_within(T,I,U,_,_),
                       M = #min{ C*32+J : pos_within(T,I,U,J,C) }.
pos_u_best(T,U,J,M) :- step(T), pos_nearest = 1, pos_within(T,_,U,J,_),
                       M = #min{ C*32+I : pos_within(T,I,U,J,C) }.
pos_match(T,I,U,J)  :- step(T), pos_within(T,I,U,J,C), pos_t_best(T,I,U,C*32+J),
                       pos_u_best(T,U,J,C*32+I).
mp_option(T,realign(U)) :- step(T), mp_on, pos_close(T,U), pos_match(T,_,U,_).
pos_realigned(T,U)  :- step(T), mp_choice(T,realign(U)).
at_place(T,P,0)     :- step(T), pos_realigned(T,U), at_place(U,P,_).
:- step(T), pos_realigned(T,U), not at_place(U,_,_).
% Where A1 (and A7) let T be at P as read, that is how it is there.
:- step(T), pos_realigned(T,_), at_place(T,P,_), may_be(T,P,_).
mp_star(T)          :- step(T), pos_realigned(T,_).
node(T,I,P,D)       :- step(T), pos_realigned(T,U), pos_match(T,I,U,J), node(U,J,P,D).
pos_node(T,I)       :- step(T), node(T,I,_,_), pos_realigned(T,_).
pos_hit(T,P,D)      :- step(T), node(T,_,P,D), pos_realigned(T,_).
:- step(T), pos_realigned(T,_), node(T,I,P,D), node(T,I,P,D2), D != D2.
:- step(T), pos_realigned(T,_), node(T,I,P,D), node(T,I2,P,D), I != I2.
:- step(T), pos_realigned(T,_), rev(T,I,I2), node(T,I,P,D), node(T,I2,P,D2), not rev(P,D,D2).
mp(T,realigned(I))  :- step(T), pos_realigned(T,_), law(T,I,_), not pos_node(T,I).
mp(T,missed(D))     :- step(T), pos_realigned(T,_), at_place(T,P,_), law(P,D,_), not pos_hit(T,P,D).
mp(T,misread(I))    :- step(T), pos_realigned(T,_), node(T,I,P,D), law(T,I,L), not law(P,D,L).
:- step(T), pos_realigned(T,_), came_by(T,J), not pos_node(T,J).
:- step(T), pos_realigned(V,_), left_by(T,V,I), not pos_node(V,I).

% -----------------------------------------------------------------------------
% P6 passed beside a confirmed revisit (pos_pass_cost < 3): M7 costs 3, more
% than any other kind, because dropping enough travels explains anything.
% Next to a revisit the scans confirm that bound is not needed: when T is at
% the place of a visit U its scans coincide with (P4's pos_seen), the travel
% into T and the travel out of T that pass a place unseen (M7) cost
% pos_pass_cost each instead: the robot stood at U's place (the scans say
% so), perception misses a place on about half the passes (pass recall
% 0.37-0.56 on the develop logs), and the passed travel is what joins the
% revisit to the unrecognised places before and after it (the forced merges
% of docs/results/real-logs.md (session 7) need one such travel).  Only where the
% map does recognise the revisit, so it never buys a merge the scans do not
% support.  Off (3, the default): every answer unchanged.
% -----------------------------------------------------------------------------
pos_joined(T)   :- step(T), pos_seen(T,U), at_place(U,P,_), at_place(T,P,_), pos_pass_cost < 3.
pos_cheap(T)    :- step(T), mp(T,passed), pos_joined(T).
pos_cheap(T)    :- step(T), mp(T,passed), arr(T,V,_,_), pos_joined(V).
#minimize { pos_pass_cost-3@4,T,passed_cheap : pos_cheap(T), step(T) }.

% -----------------------------------------------------------------------------
% P7 tie-break (pos_tiebreak = 1): SSH's metrical layer chooses among maps
% the topology (and every cost above) cannot tell apart.  When several maps
% are preferred at every other priority (a revisit that must be at *some*
% earlier place, at the same cost whichever), the one printed was the first
% optimum clingo met, which depends on the solving history (online: the
% revisit search's extra solves).  P7 adds, at priority -1, below every
% other level (misperception 4, A9 repair 3, places 2, paths/segments 1,
% soft A9 0), for each visit T at the place of an earlier visit U of its
% trace, the distance in cm from T to the nearest such U (ties: the lower
% U).  So of the tied optima the one whose revisits agree best with
% odometry is preferred; maps optimal at the levels above are unchanged
% (a lower level never changes them).  The distance is the "alpha max plus
% beta min" estimate 0.960*max(dx,dy) + 0.398*min(dx,dy) (within 4 % of
% Euclidean; no square root in ASP); "nearest" compares pos_pair's exact
% squared distances.  Only pairs P1 does not keep apart (the others are
% never one place).  The library judges `unique` and counts candidates on
% the levels above -1 only (bridge/abduce/abducer.py), so P7 never makes a
% tied map look unique.  Off (0, the default) or without position/3 facts:
% no atom, every answer unchanged.
% -----------------------------------------------------------------------------
pos_tb_pair(T,U,D2) :- step(T), pos_tiebreak = 1, pos_pair(T,U,D2,_), not pos_apart(T,U).
pos_tb_cm(T,U,C)    :- step(T), pos_tb_pair(T,U,_), position(T,X,Y), position(U,X2,Y2),
                       A = |X-X2|, B = |Y-Y2|, A >= B, C = (960*A + 398*B)/1000.
pos_tb_cm(T,U,C)    :- step(T), pos_tb_pair(T,U,_), position(T,X,Y), position(U,X2,Y2),
                       A = |X-X2|, B = |Y-Y2|, A < B, C = (960*B + 398*A)/1000.
pos_tb_with(T,U)    :- step(T), pos_tb_pair(T,U,_), at_place(T,P,_), at_place(U,P,_).
pos_tb_nearer(T,U)  :- step(T), pos_tb_pair(T,U,D2), pos_tb_with(T,U2), pos_tb_pair(T,U2,E2), E2 < D2.
pos_tb_nearer(T,U)  :- step(T), pos_tb_pair(T,U,D2), pos_tb_with(T,U2), pos_tb_pair(T,U2,D2), U2 < U.
#minimize { C@-1,T,pos_tiebreak : pos_tb_with(T,U), pos_tb_cm(T,U,C), not pos_tb_nearer(T,U), step(T) }.
