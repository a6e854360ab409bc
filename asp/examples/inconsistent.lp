% Inconsistent observations: the robot leaves a dead end (visit 0) north to
% a T junction (visit 1), turns round and travels back south along the
% corridor it came by, but then reports a four-way crossing (visit 2).
% By A2 and A3 the way back leads to the dead end, whose star has two
% dstates, not four: no map explains the observations after visit 2
% (visits 0..1 still have one).  `python -m bridge solve` exits 1.
dstate(0,0,midline). dstate(0,1,deadend). reverse(0,0,1). reverse(0,1,0).
heading(0,0,90). heading(0,1,270).
travel(0,0,0). travel_length(0,1200).
dstate(1,0,deadend). dstate(1,1,midline). dstate(1,2,midline). dstate(1,3,midline).
reverse(1,0,2). reverse(1,2,0). reverse(1,1,3). reverse(1,3,1).
heading(1,0,90). heading(1,1,0). heading(1,2,270). heading(1,3,180).
travel(1,2,0). travel_length(1,1190).
dstate(2,0,midline). dstate(2,1,midline). dstate(2,2,midline). dstate(2,3,midline).
reverse(2,0,2). reverse(2,2,0). reverse(2,1,3). reverse(2,3,1).
heading(2,0,270). heading(2,1,180). heading(2,2,90). heading(2,3,0).
