// curves only, no surface
Point(1) = {0, -0.5, 0, 0.1}; Point(2) = {2, -0.5, 0, 0.1}; Point(3) = {2, 0.5, 0, 0.1}; Point(4) = {0, 0.5, 0, 0.1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Physical Curve("wall") = {1, 2, 3, 4};
