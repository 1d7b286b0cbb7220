// an overhanging block: the top (z = 0.1) reaches 2 cm beyond its footprint on every side
Point(1) = {0, -0.5, 0, 0.1}; Point(2) = {2, -0.5, 0, 0.1}; Point(3) = {2, 0.5, 0, 0.1}; Point(4) = {0, 0.5, 0, 0.1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Point(5) = {0.9, -0.1, 0}; Point(6) = {1.1, -0.1, 0}; Point(7) = {1.1, 0.1, 0}; Point(8) = {0.9, 0.1, 0};
Point(9) = {0.88, -0.12, 0.1}; Point(10) = {1.12, -0.12, 0.1}; Point(11) = {1.12, 0.12, 0.1}; Point(12) = {0.88, 0.12, 0.1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Line(9) = {9, 10}; Line(10) = {10, 11}; Line(11) = {11, 12}; Line(12) = {12, 9};
Line(13) = {5, 9}; Line(14) = {6, 10}; Line(15) = {7, 11}; Line(16) = {8, 12};
Curve Loop(1) = {1, 2, 3, 4}; Curve Loop(2) = {5, 6, 7, 8}; Plane Surface(1) = {1, 2};
Curve Loop(3) = {9, 10, 11, 12}; Plane Surface(2) = {3};
Curve Loop(4) = {5, 14, -9, -13}; Plane Surface(3) = {4};
Curve Loop(5) = {6, 15, -10, -14}; Plane Surface(4) = {5};
Curve Loop(6) = {7, 16, -11, -15}; Plane Surface(5) = {6};
Curve Loop(7) = {8, 13, -12, -16}; Plane Surface(6) = {7};
Transfinite Curve{13, 14, 15, 16} = 2;
Physical Curve("wall") = {1, 3, 4}; Physical Curve("outflow") = {2};
Physical Surface("chute") = {1, 2, 3, 4, 5, 6};
