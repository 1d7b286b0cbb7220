// Darmstadt chute with a cone (a smooth bump when its ramp is wide) and, beside it, a small
// tetrahedral wedge: two obstacles from the library composed in one chute.
DefineConstant[
  chute_length = {1.915, Name "chute_length"},
  chute_width = {1.1, Name "chute_width"},
  cone_center_x = {0.700, Name "cone_center_x"},
  cone_center_y = {0.150, Name "cone_center_y"},
  cone_height = {0.060, Name "cone_height"},
  cone_top = {0.010, Name "cone_top"},          // top radius [m]
  cone_base = {0.080, Name "cone_base"},        // base radius [m]
  cone_facets = {16, Name "cone_facets"},
  wedge_x = {0.650, Name "wedge_x"},
  wedge_height = {0.100, Name "wedge_height"},
  size_far = {0.012, Name "size_far"},
  size_near = {0.004, Name "size_near"},
  refine_distance = {0.08, Name "refine_distance"}
];
Include "lib/obstacles.geo";
obstacle_height = cone_height;
cone_x = cone_center_x; cone_y = cone_center_y; cone_top_radius = cone_top; cone_base_radius = cone_base;
cone_sides = cone_facets;
Call ObstacleCone;
obstacle_height = wedge_height;
wedge_apex_x = wedge_x; wedge_y = -0.150; wedge_back_width = 0.100; wedge_base_length = 0.100 * Sqrt(3) / 2;
wedge_back_ramp = 0.010;
Call ObstacleWedge;
Call ChuteWithObstacles;
