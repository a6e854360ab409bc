% Classic view mode (asp/views.lp): there and back along one corridor.
% Step 0 at place A facing B; travel to B; turn around; travel back; turn
% around, facing the way step 0 faced.  One view everywhere ("a").
%
% Expected (-n 0 --opt-mode=ignore): 2 candidate maps:
%   dstate_of 0 1 2 3 4  (3 places: nothing says the robot is back at A)
%   dstate_of 0 1 2 3 0  (2 places: step 4 is step 0's dstate, so back at A)
% Preferred: the second, cost 2 places, 4 dstates, 1 path.
view(0,a). act(0,travel).
view(1,a). act(1,turn_around).
view(2,a). act(2,travel).
view(3,a). act(3,turn_around).
view(4,a).
