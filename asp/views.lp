% =============================================================================
% views.lp -- the classic view-based SSH map abducer (SPEC section 3, V1-V9).
%
%   python -m clingo asp/views.lp FACTS.lp                        preferred map
%   python -m clingo asp/views.lp FACTS.lp -n 0 --opt-mode=ignore  all candidates
%
% Input: view(T,W) for the steps T = 0..n and act(T,A) for the action between
% step T and T+1 (travel | turn_left | turn_right | turn_around).
%
% A candidate map is an identification of steps with distinctive states
% (dstates): v_ds(T,S) says step T is the dstate first seen at step S.  That
% is the ONLY choice.  Visits and chains are fixed by the actions; places,
% paths, the direction each step faces and the order along paths are derived
% from the identification by positive (stratified) rules, so each answer set
% is exactly one identification and `-n 0 --opt-mode=ignore` counts them.
%
% Everything lives in `#program base` and every rule depends on view/2 or
% act/2, so the file is inert for LPM-mode facts (asp/ssh.lp includes it).
% Helper predicates carry the private prefix v_.  Each axiom has a switch
% v1..v9 (default 1): `-c v5=0` turns V5 off, for the conformance tests.
%
% Cost: the relations below are over pairs of steps (O(n^2) atoms, O(n^3)
% ground rules for v_same), over pairs of visits and of chains (closures
% cubic in the number of visits / chains) and over pairs of travels (V9);
% the solver never needs a representative to reject a map.
% =============================================================================
#program base.

#const v1 = 1.  #const v2 = 1.  #const v3 = 1.  #const v4 = 1.  #const v5 = 1.  % [0..1] rule switches
#const v6 = 1.  #const v7 = 1.  #const v8 = 1.  #const v9 = 1.  % [0..1] rule switches

#defined view/2.
#defined act/2.

% -----------------------------------------------------------------------------
% Observations: steps, and the two fixed groupings of steps the actions make.
%   v_visit(T,U):   step T belongs to the visit (run of steps joined by turns)
%                   that starts at step U.
%   v_chain(T,C,Q): step T belongs to the chain (run of steps joined by travel
%                   or turn_around) that starts at step C; Q = 0 when T faces
%                   the way step C faces, 1 when it faces the other way
%                   (the parity of the turn_arounds between C and T).
% -----------------------------------------------------------------------------
v_step(T)            :- view(T,_).
v_has_steps        :- v_step(_).
v_turn(turn_left; turn_right; turn_around) :- v_has_steps.
v_side(turn_left; turn_right)              :- v_has_steps.

v_turned_into(T+1)   :- act(T,A), v_turn(A).
v_visit(T,T)         :- v_step(T), not v_turned_into(T).
v_visit(T+1,U)       :- v_visit(T,U), act(T,A), v_turn(A), v_step(T+1).
v_visit_start(U)     :- v_visit(_,U).

v_chained_into(T+1)  :- act(T,travel).
v_chained_into(T+1)  :- act(T,turn_around).
v_chain(T,T,0)       :- v_step(T), not v_chained_into(T).
v_chain(T+1,C,Q)     :- v_chain(T,C,Q), act(T,travel), v_step(T+1).
v_chain(T+1,C,1-Q)   :- v_chain(T,C,Q), act(T,turn_around), v_step(T+1).
v_chain_start(C)     :- v_chain(_,C,_).

% v_travel(T): the step T is left by a travel that arrives at step T+1.
v_travel(T)          :- act(T,travel), v_step(T), v_step(T+1).

% -----------------------------------------------------------------------------
% V1 views: identified steps have the same view.
% Encoded in the domain of the choice: step T may be identified only with an
% earlier step S of the same view (with v1=0, with any earlier step).
% -----------------------------------------------------------------------------
v_cand(T,S) :- v1 = 1, view(T,W), view(S,W), S < T.
v_cand(T,S) :- v1 = 0, v_step(T), v_step(S), S < T.

% -----------------------------------------------------------------------------
% The choice: every step is a new dstate (v_ds(T,T)) or the dstate of an
% earlier step S, which must itself be a new dstate (then S is the first step
% of that dstate).  So each partition of the steps into dstates has exactly
% one representation: the identification IS the answer set.
%   v_same(T1,T2), T1 < T2: steps T1 and T2 are the same dstate.
% -----------------------------------------------------------------------------
1 { v_ds(T,S) : v_cand(T,S) ; v_ds(T,T) } 1 :- v_step(T).
:- v_ds(T,S), S < T, not v_ds(S,S).

v_same(T1,T2) :- v_ds(T1,S), v_ds(T2,S), T1 < T2.

% -----------------------------------------------------------------------------
% V2 determinism: the same dstate and the same action always lead to the same
% dstate (the causal schema <ds, a, ds'> is a function of ds and a).
% -----------------------------------------------------------------------------
:- v2 = 1, v_same(T1,T2), act(T1,A), act(T2,A), not v_same(T1+1,T2+1).

% -----------------------------------------------------------------------------
% V3 places: a visit is a run of steps joined by turns; a place is a class of
% visits that share a dstate (nothing else merges places).
%   v_vlink(U,V): visits U and V share a dstate (both directions);
%   v_vreach(U,V): U and V are at the same place (reflexive-transitive
%   closure over the visits; with v3=0 every visit is a place of its own).
%   v_sameplace(T1,T2), T1 < T2: the two steps are at the same place.
% The place of a step is named by the first step of its earliest visit
% (v_place_rep); v_place(T,P) is the shown place(T,P).
% -----------------------------------------------------------------------------
v_vlink(U,V) :- v3 = 1, v_same(T1,T2), v_visit(T1,U), v_visit(T2,V), U != V.
v_vlink(V,U) :- v_vlink(U,V).
v_vreach(U,U) :- v_visit_start(U).
v_vreach(U,W) :- v_vreach(U,V), v_vlink(V,W).

v_sameplace(T1,T2) :- v_visit(T1,U), v_visit(T2,V), T1 < T2, v_vreach(U,V).

v_place_later(U)  :- v_vreach(U,V), V < U.
v_place_rep(U)    :- v_visit_start(U), not v_place_later(U).
v_place(T,P)      :- v_visit(T,U), v_vreach(U,P), P <= U, v_place_rep(P).

% -----------------------------------------------------------------------------
% V4: a travel changes the place.
% -----------------------------------------------------------------------------
:- v4 = 1, v_travel(T), v_visit(T,U), v_visit(T+1,V), v_vreach(U,V).

% -----------------------------------------------------------------------------
% V5 paths: a chain is a run of steps joined by travel (direction kept) or
% turn_around (direction flipped); a path is a class of chains that share a
% dstate (nothing else merges paths), each step facing one of its two
% directions.
%   v_clink(C1,C2,O): chains C1 != C2 share a dstate; O = 0 when C2's
%       parity-0 direction is C1's parity-0 direction, 1 when it is the other.
%   v_creach(C,E,O): chain E is on C's path, with orientation O relative to C
%       (closure over the chains; with v5=0 every chain is a path of its own).
% A consistent map (V6) gives each chain one orientation relative to any
% other chain of its path.  From these:
%   v_samepath(T1,T2), T1 < T2: the steps are on the same path;
%   v_samedir(T1,T2),  T1 < T2: ... and face the same direction along it.
% A path is named by its first chain (v_path_rep); v_spath(T,R,X): step T is
% on the path of chain R facing R's direction (X = 0) or the other (X = 1).
% -----------------------------------------------------------------------------
v_clink(C1,C2,(Q1+Q2)\2) :- v5 = 1, v_same(T1,T2),
                            v_chain(T1,C1,Q1), v_chain(T2,C2,Q2), C1 != C2.
v_clink(C2,C1,O) :- v_clink(C1,C2,O).
v_creach(C,C,0)  :- v_chain_start(C).
v_creach(C,E,(O1+O2)\2) :- v_creach(C,D,O1), v_clink(D,E,O2).

v_samepath(T1,T2) :- v_chain(T1,C1,_), v_chain(T2,C2,_), T1 < T2, v_creach(C1,C2,_).
v_samedir(T1,T2)  :- v_chain(T1,C1,Q1), v_chain(T2,C2,Q2), T1 < T2,
                     v_creach(C1,C2,(Q1+Q2)\2).

v_path_later(C)   :- v_creach(C,D,_), D < C.
v_path_rep(C)     :- v_chain_start(C), not v_path_later(C).
v_spath(T,R,(Q+O)\2) :- v_chain(T,C,Q), v_creach(R,C,O), R <= C, v_path_rep(R).

% -----------------------------------------------------------------------------
% V6: no dstate faces both ways along its path.
% Within one chain, two steps of one dstate have the same parity.  Across
% chains, every link fixes the relative orientation of two chains, so a
% dstate faces both ways exactly when some chain is reached from another
% with both orientations (an odd cycle of links); this also makes the
% direction each step faces (v_samedir, v_spath) unique.
% -----------------------------------------------------------------------------
:- v6 = 1, v_same(T1,T2), v_chain(T1,C,Q1), v_chain(T2,C,Q2), Q1 != Q2.
:- v6 = 1, v_creach(C,E,0), v_creach(C,E,1).

% -----------------------------------------------------------------------------
% V7: turn_left / turn_right end on another path.
% -----------------------------------------------------------------------------
:- v7 = 1, act(T,A), v_side(A), v_step(T+1),
   v_chain(T,C1,_), v_chain(T+1,C2,_), v_creach(C1,C2,_).

% -----------------------------------------------------------------------------
% V8 one dstate per path direction: two steps at one place, on one path,
% facing the same way, are the same dstate.
% -----------------------------------------------------------------------------
:- v8 = 1, v_sameplace(T1,T2), v_samedir(T1,T2), not v_same(T1,T2).

% -----------------------------------------------------------------------------
% V9 order (A5): a travel facing one direction of a path puts its start place
% before its end place in that direction; the order must be strict.
% Encoded over oriented travels: (T,0) is travel T as observed (from the
% place of step T to the place of step T+1), (T,1) the same travel read
% backwards.  v_tnext(T1,X1,T2,X2): both run the same way along one path and
% (T2,X2) starts at the place where (T1,X1) ends.  The order is strict iff no
% oriented travel reaches itself.  A travel that stays at its place is V4's
% case, not an order edge, so V9 judges cycles through two or more places
% (with V4 on, the two readings agree).
% -----------------------------------------------------------------------------
v_tnode(T)      :- v_travel(T), v_visit(T,U), v_visit(T+1,V), not v_vreach(U,V).
v_tail(T,0,U)   :- v_tnode(T), v_visit(T,U).
v_tail(T,1,V)   :- v_tnode(T), v_visit(T+1,V).
v_head(T,0,V)   :- v_tnode(T), v_visit(T+1,V).
v_head(T,1,U)   :- v_tnode(T), v_visit(T,U).
% v_trel(T1,T2,O): travels T1 and T2 are on one path; O = 0 same direction.
v_trel(T1,T2,(Q1+Q2+O)\2) :- v_tnode(T1), v_tnode(T2),
                             v_chain(T1,C1,Q1), v_chain(T2,C2,Q2), v_creach(C1,C2,O).
v_tnext(T1,X1,T2,X2) :- v_trel(T1,T2,(X1+X2)\2), X1 = 0..1, X2 = 0..1,
                        v_head(T1,X1,U), v_tail(T2,X2,V), v_vreach(U,V).
v_tafter(T1,X1,T2,X2) :- v_tnext(T1,X1,T2,X2).
v_tafter(T1,X1,T3,X3) :- v_tafter(T1,X1,T2,X2), v_tnext(T2,X2,T3,X3).
:- v9 = 1, v_tafter(T,X,T,X).

% -----------------------------------------------------------------------------
% Preference (the circumscription policy of this mode, lexicographic):
% fewest places (priority 3), then fewest dstates (2), then fewest paths (1).
% -----------------------------------------------------------------------------
#minimize { 1@3,P,v_place  : v_place_rep(P) }.
#minimize { 1@2,S,v_dstate : v_ds(S,S) }.
#minimize { 1@1,C,v_path   : v_path_rep(C) }.

% -----------------------------------------------------------------------------
% Shown atoms (SPEC section 4), classic mode.  Dstates are named by their
% first step, places by the first step of their first visit.
%   place(T,P), dstate_of(T,S):  for every step T.
%   on_path(P,D,Pa,Dir): dstate D (a first step) at place P lies on path
%       Pa = (P0,D0), the smallest (place, dstate) pair on the path in the
%       lexicographic order; Dir is pos when D faces the way D0 faces, neg
%       otherwise.
%   segment(P,D,Q,E): an observed travel left dstate D of place P and arrived
%       at dstate E of place Q (A3 is not imposed in this mode, so no implied
%       reverse segments are shown).
% on_path/4 and segment/4 are for reading a map; their ground size grows
% with (steps x places)^2, far more than the axioms above, so counting
% interfaces switch them off with `-c v_display=0` (place/2 and dstate_of/2
% stay: they ARE the map).
% -----------------------------------------------------------------------------
#const v_display = 1.  % [0..1] display atoms on/off

% v_node_less(D,E): dstates D and E are on one path and node (place(D), D)
% is smaller than (place(E), E).  Places are compared visit by visit.
v_vplace(U,P)      :- v_display = 1, v_visit_start(U), v_vreach(U,P), P <= U, v_place_rep(P).
v_vplace_lt(U,V)   :- v_display = 1, v_vplace(U,P), v_vplace(V,Q), P < Q.
v_on_one_path(D,E) :- v_display = 1, v_samepath(D,E), v_ds(D,D), v_ds(E,E).
v_on_one_path(E,D) :- v_on_one_path(D,E).
v_node_less(D,E)   :- v_on_one_path(D,E), v_visit(D,U), v_visit(E,V), v_vplace_lt(U,V).
v_node_less(D,E)   :- v_on_one_path(D,E), D < E, v_sameplace(D,E).
v_not_head(E)      :- v_node_less(_,E).
v_path_head(D)     :- v_display = 1, v_ds(D,D), not v_not_head(D).
% v_path_of(D,D0,Dir): dstate D lies on the path whose smallest node is D0.
v_path_of(D,D,pos)   :- v_path_head(D).
v_path_of(D,D0,pos)  :- v_path_head(D0), v_on_one_path(D0,D), D0 < D, v_samedir(D0,D).
v_path_of(D,D0,pos)  :- v_path_head(D0), v_on_one_path(D0,D), D < D0, v_samedir(D,D0).
v_path_of(D,D0,neg)  :- v_path_head(D0), v_on_one_path(D0,D), D0 < D, not v_samedir(D0,D).
v_path_of(D,D0,neg)  :- v_path_head(D0), v_on_one_path(D0,D), D < D0, not v_samedir(D,D0).
v_on_path(P,D,(P0,D0),Dir) :- v_path_of(D,D0,Dir), v_place(D,P), v_place(D0,P0), P0 <= P, P <= D, P0 <= D0.

% Observed segments: the source (place, dstate) of each travel, then the pair.
v_seg_end(T,P,D)   :- v_display = 1, v_step(T), v_place(T,P), v_ds(T,D), P <= D.
v_segment(P,D,Q,E) :- v_travel(T), v_seg_end(T,P,D), v_seg_end(T+1,Q,E).

#show.                      % only the atoms below (harmless next to ssh.lp's #show p/n)
#show place(T,P)            : v_place(T,P).
#show dstate_of(T,S)        : v_ds(T,S).
#show on_path(P,D,Pa,Dir)   : v_on_path(P,D,Pa,Dir).
#show segment(P,D,Q,E)      : v_segment(P,D,Q,E).
