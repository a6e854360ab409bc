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
arr(T,V,I,J) :- step(T), travel(V,I,J), T = V+1.
arr(T,V,I,J) :- step(T), travel(V,I,T,J).
arrived(T)   :- step(T), arr(T,_,_,_).

% Traces: a visit no travel arrives at starts one.  start_of(T,S) names the
% trace by its first visit; pos(T,N) is the number of travels since then.
start_of(T,T)  :- step(T), not arrived(T).
start_of(T,S)  :- step(T), arr(T,V,_,_), start_of(V,S).
pos(T,0)       :- step(T), not arrived(T).
pos(T,N+1)     :- step(T), arr(T,V,_,_), pos(V,N).

% same_trace(T,U,N): earlier visit U is in T's trace, N travels before T.
% Only for pairs that may be one place (trace_pair: local.lp's rotation
% candidates, or with misperception on every earlier visit, whose stars may
% differ by a fragment): A7 compares no other pair, and all pairs would be
% quadratic in visits (380,000 atoms on a 20x20 office).
trace_pair(T,U) :- step(T), rotation_candidate(T,U,0).
trace_pair(T,U) :- step(T), misperception != 0, visit(T), visit(U), U < T.
same_trace(T,U,N) :- step(T), trace_pair(T,U), start_of(T,S), start_of(U,S),
                     pos(T,A), pos(U,B), N = A-B.

% gap(T,I,G): clockwise angle from dstate I to the next one, degrees 0..359.
gap(T,I,G)   :- step(T), hd(T,I,A), k(T,K), hd(T,(I+1)\K,B), G = (A-B+360)\360.

% tlen(T,L): length of the travel arriving at T, in cm.
tlen(T,L)    :- step(T), arr(T,V,_,_), travel_length(V,L).
