% T-maze: a junction J with corridors west, east and south, a dead end at each
% end (Ls south, Le east, Lw west).  The robot starts at Ls facing north,
% goes to J, east to Le, back to J, west to Lw, back to J, south to Ls.
% Headings are true world headings (no drift).  Expected: 4 places
% {0,2,4 and J=1 with visits 1,3,5; visit 6 at 0}, 2 paths, 3 segments.
% Visit 0: Ls.  N out (midline), S in (deadend).
dstate(0,0,midline). dstate(0,1,deadend). reverse(0,0,1). reverse(0,1,0).
heading(0,0,90). heading(0,1,270).
travel(0,0,0). travel_length(0,1000).
% Visit 1: J, arrived facing north (on the stem's inward dstate).
dstate(1,0,deadend). dstate(1,1,midline). dstate(1,2,midline). dstate(1,3,midline).
reverse(1,0,2). reverse(1,2,0). reverse(1,1,3). reverse(1,3,1).
heading(1,0,90). heading(1,1,0). heading(1,2,270). heading(1,3,180).
travel(1,1,0). travel_length(1,800).
% Visit 2: Le, arrived facing east.
dstate(2,0,deadend). dstate(2,1,midline). reverse(2,0,1). reverse(2,1,0).
heading(2,0,0). heading(2,1,180).
travel(2,1,0). travel_length(2,810).
% Visit 3: J, arrived facing west.
dstate(3,0,midline). dstate(3,1,deadend). dstate(3,2,midline). dstate(3,3,midline).
reverse(3,0,2). reverse(3,2,0). reverse(3,1,3). reverse(3,3,1).
heading(3,0,180). heading(3,1,90). heading(3,2,0). heading(3,3,270).
travel(3,0,0). travel_length(3,600).
% Visit 4: Lw, arrived facing west.
dstate(4,0,deadend). dstate(4,1,midline). reverse(4,0,1). reverse(4,1,0).
heading(4,0,180). heading(4,1,0).
travel(4,1,0). travel_length(4,590).
% Visit 5: J, arrived facing east.
dstate(5,0,midline). dstate(5,1,midline). dstate(5,2,midline). dstate(5,3,deadend).
reverse(5,0,2). reverse(5,2,0). reverse(5,1,3). reverse(5,3,1).
heading(5,0,0). heading(5,1,270). heading(5,2,180). heading(5,3,90).
travel(5,1,0). travel_length(5,1010).
% Visit 6: Ls, arrived facing south.
dstate(6,0,deadend). dstate(6,1,midline). reverse(6,0,1). reverse(6,1,0).
heading(6,0,270). heading(6,1,90).
