% Classic view mode (asp/views.lp): four left turns at one place, one view.
% V8 makes every path one dstate here, V7 makes consecutive dstates differ,
% V2 makes the sequence follow a successor function.
%
% Expected (-n 0 --opt-mode=ignore): 7 candidate maps (dstate_of of steps 0..4):
%   0 1 2 3 4 | 0 1 0 1 0 | 0 1 2 0 1 | 0 1 2 3 0 | 0 1 2 1 2 | 0 1 2 3 1 | 0 1 2 3 2
% Preferred: 0 1 0 1 0 (1 place, 2 dstates, 2 paths), unique.
view(0,a). act(0,turn_left).
view(1,a). act(1,turn_left).
view(2,a). act(2,turn_left).
view(3,a). act(3,turn_left).
view(4,a).
