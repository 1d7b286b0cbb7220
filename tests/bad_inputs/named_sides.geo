// a chute whose side walls are named "sides": a scene must map the name
Point(1) = {0, -0.5, 0, 0.1}; Point(2) = {2, -0.5, 0, 0.1}; Point(3) = {2, 0.5, 0, 0.1}; Point(4) = {0, 0.5, 0, 0.1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Physical Curve("sides") = {1, 3};
Physical Curve("wall") = {4};
Physical Curve("outflow") = {2};
Physical Surface("chute") = {1};
