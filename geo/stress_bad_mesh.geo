// Valid but bad meshes for the stress suite (tests/stress, docs/stability.md): a 1 m x 0.2 m
// channel, walls all round, meshed as
//   mesh_kind 0: slivers, a structured grid of 5 mm x 100 mm cells cut into triangles (aspect 20);
//   mesh_kind 1: strong size grading, 1 mm at the point (0.5, 0.1) to 50 mm within 0.3 m;
//   mesh_kind 2: anisotropic, a transfinite grid whose cells grow by 8 % per column along x.
DefineConstant[
  mesh_kind = {0, Name "mesh_kind"}
];
Point(1) = {0, 0, 0, 0.05}; Point(2) = {1, 0, 0, 0.05};
Point(3) = {1, 0.2, 0, 0.05}; Point(4) = {0, 0.2, 0, 0.05};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
If (mesh_kind == 0)
  Transfinite Curve{1, 3} = 201;
  Transfinite Curve{2, 4} = 3;
  Transfinite Surface{1};
ElseIf (mesh_kind == 1)
  Point(5) = {0.5, 0.1, 0, 0.001};
  Point{5} In Surface{1};
  Field[1] = Distance; Field[1].PointsList = {5};
  Field[2] = Threshold; Field[2].InField = 1;
  Field[2].SizeMin = 0.001; Field[2].SizeMax = 0.05; Field[2].DistMin = 0; Field[2].DistMax = 0.3;
  Background Field = 2;
  Mesh.MeshSizeFromPoints = 0; Mesh.MeshSizeExtendFromBoundary = 0;
Else
  Transfinite Curve{1} = 41 Using Progression 1.08;
  Transfinite Curve{3} = 41 Using Progression 1 / 1.08;
  Transfinite Curve{2, 4} = 21;
  Transfinite Surface{1};
EndIf
Mesh.Algorithm = 6;
Physical Curve("wall") = {1, 2, 3, 4};
Physical Surface("channel") = {1};
