% =============================================================================
% ssh.lp -- entry of the SSH map abducer (SPEC.md sections 1-5).
%
%   python -m clingo asp/ssh.lp FACTS.lp                        preferred map
%   python -m clingo asp/ssh.lp FACTS.lp -n 0 --opt-mode=ignore  all candidates
%
% LPM mode (dstate/3 facts).  Every rule that belongs to one visit carries the
% body literal step(T): T is the visit it is about, and every atom it defines
% has T in it.  From the command line step(T) holds for every visit and all is
% ground at once.  The online abducer (bridge/abducer.py) loads the same rules
% into a `#program step(t)` part, with step(T) replaced by T = t, and grounds
% one visit at a time on a single clingo.Control; no rule of a later step ever
% defines an atom of an earlier one.  Rules without step(T) are display only
% (display.lp) and are not used online.  Classic view mode (view/2 facts) is
% views.lp.
%
% Axiom switches: every axiom block is guarded by a constant a1..a7 (default 1)
% so that the conformance tests can show each one bites: -c a5=0 turns A5 off.
% =============================================================================

% Every #const has its default here and its allowed range as the [LO..HI]
% that starts the comment of its line (for every #const of the line); the
% library reads both (bridge/abduce/constants.py), so this is the one
% definition of each constant, and -c values outside a range are an input
% error of `python -m bridge`.
#const head_tol = 30.    % [0..180] degrees: A1 radial angles, A7 base tolerance
#const head_drift = 10.  % [0..146] degrees per sqrt(travel): A7 tolerance growth (146^2 * 100000 visits < 2^31)
#const len_abs = 100.    % [0..100000] cm: A6 absolute length tolerance
#const len_rel = 25.     % [0..100] percent of the longer travel: A6 relative tolerance
#const a1 = 1.  #const a2 = 1.  #const a3 = 1.  #const a4 = 1.  % [0..1] axiom switches
#const a5 = 1.  #const a6 = 1.  #const a7 = 1.                  % [0..1] axiom switches
#const a2_pairs = 0.  % [0..1] A2 encoding (causal.lp): 0 node bits at busy places (single-shot), 1 pairs of observations everywhere (the online abducer sets it)
#const a2_bits_from = 100.  % [0..100000] visits that may be at a place from which A2 uses node bits there (a2_pairs = 0; same maps)
#const a5_walk = 0.  % [0..1] A5 encoding (topology.lp): 0 chain labels (single-shot), 1 a walk per step (the online abducer sets it)
#const retrace = 1.  % [0..1] retraced visits placed by A2 and A3 before the choice (causal.lp): 1 on, 0 off (same maps)
#const a2_witness = 1.  % [0..1] A2 for retraced visits against the observation they retrace alone, no pairs (causal.lp): 1 on, 0 off (same maps)
#const appearance = 1.  % [0..3] A9 (extension): 0 off, 1 hard, 2 soft, 3 repair (docs/SPEC-extensions.md)
#const misperception = 0.  % [0..2] M1-M6 (extension): 0 off, 1 on, 2 also M1b (misperception.lp, docs/SPEC-extensions.md)
#const mp_laws = 0.  % [0..1] M1o (extension): 1 = M1 and M1b at the visits named by mp_open/1 facts only, with misperception 0 (misperception.lp, docs/SPEC-extensions.md M1o)
#const mp_turn = 60.        % [0..180] degrees: M5/M6, a misread dstate lies this close to the one read

step(T) :- dstate(T,_,_).

#include "input.lp".      % visits, stars, travels, traces (no choices)
#include "local.lp".      % A1 local topology: which earlier places a visit may be
#include "causal.lp".     % the map choice, A2 determinism, A3 reversibility
#include "topology.lp".   % A4 paths (counting), A5 order
#include "metrical.lp".   % A6 lengths, A7 headings
#include "preference.lp". % the circumscription policy
#include "appearance.lp". % A9 appearance (extension; inert without its facts)
#include "misperception.lp". % M1-M6 perception errors (extension; inert when off)
#include "position.lp".   % P1-P3 visit positions (extension; inert when off)
#include "display.lp".    % shown atoms, path classes for display
#include "views.lp".      % classic view mode V1-V9 (inert without view/2 facts)
