% Classic view mode (asp/views.lp): the preference puts places before dstates.
% travel, three left turns, travel, turn around.
%   step 6 = step 0 (back at the start):    2 places, 6 dstates, 3 paths
%   3 = 1, 4 = 2 (the left turns went round): 3 places, 5 dstates, 2 paths
% Expected preferred map: dstate_of 0 1 2 3 4 5 0 (cost 2 6 3), unique.
view(0,a). act(0,travel).
view(1,a). act(1,turn_left).
view(2,a). act(2,turn_left).
view(3,a). act(3,turn_left).
view(4,a). act(4,travel).
view(5,a). act(5,turn_around).
view(6,a).
