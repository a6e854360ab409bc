% =============================================================================
% input.lp -- the observations of visit T, normalised (SPEC section 1).
% No choices here: everything is a function of the facts.
% =============================================================================

% Optional predicates of the schema (a file may lack any of them).
#defined dstate/3.  #defined reverse/3.  #defined travel/3.  #defined travel/4.
#defined travel_length/2.  #defined heading/3.

visit(T)     :- step(T), dstate(T,_,_).
k(T,K)       :- step(T), K = #count{ I : dstate(T,I,_) }.
law(T,I,L)   :- step(T), dstate(T,I,L).
rev(T,I,J)   :- step(T), reverse(T,I,J).
hd(T,I,A)    :- step(T), heading(T,I,A).

% arr(T,V,I,J): the travel arriving at visit T left visit V along I and
% arrived on T's dstate J.  travel/3 arrives at the next visit, travel/4 at W.
% (Trace structure is a function of the facts alone: an online driver that
% finds a kidnapping drops the travel and replays, see bridge/abducer.py.)
arr(T,V,I,J) :- step(T), V = T-1, travel(V,I,J).
arr(T,V,I,J) :- step(T), travel(V,I,T,J).
arrived(T)   :- step(T), arr(T,_,_,_).

% Traces: a visit no travel arrives at starts one.  start_of(T,S) names the
% trace by its first visit; pos(T,N) is the number of travels since then.
start_of(T,T)  :- step(T), not arrived(T).
start_of(T,S)  :- step(T), arr(T,V,_,_), start_of(V,S).
pos(T,0)       :- step(T), not arrived(T).
pos(T,N+1)     :- step(T), arr(T,V,_,_), pos(V,N).

% same_trace(T,U,N): earlier visit U is in T's trace, N travels before T.
% Only for pairs that may be one place (the same cand_key of local.lp, or
% with misperception on every earlier visit, whose stars may differ by a
% fragment), and only N up to a7_span: A7 compares no other pair (with
% N > a7_span even 180 degrees is within head_tol + head_drift * sqrt(N)),
% and all pairs would be quadratic in visits (380,000 atoms on a 20x20
% office; a corridor driven back and forth 1,000 times has 500,000 pairs
% of one place, 225 of each visit's within the span).
a7_span(((180-head_tol)**2-1) / (head_drift**2)) :- head_drift > 0.
a7_span(1000000000) :- head_drift = 0.
at_pos(S,A,T) :- step(T), start_of(T,S), pos(T,A).
% (B is counted out over the span, so the grounder looks each position up
% instead of going through every earlier visit of the trace.)
same_trace(T,U,A-B) :- step(T), start_of(T,S), pos(T,A), a7_span(M), B = (A-M+|A-M|)/2..A-1,
                       at_pos(S,B,U), cand_key(T,C), cand_key(U,C), misperception = 0.
same_trace(T,U,A-B) :- step(T), start_of(T,S), pos(T,A), a7_span(M), B = (A-M+|A-M|)/2..A-1,
                       at_pos(S,B,U), misperception != 0.

% gap(T,I,G): clockwise angle from dstate I to the next one, degrees 0..359.
gap(T,I,G)   :- step(T), hd(T,I,A), k(T,K), hd(T,(I+1)\K,B), G = (A-B+360)\360.

% tlen(T,L): length of the travel arriving at T, in cm.
tlen(T,L)    :- step(T), arr(T,V,_,_), travel_length(V,L).
