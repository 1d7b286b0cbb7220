// A channel with one obstacle for the stress suite (tests/stress, docs/stability.md): a block
// (obstacle_kind 0) whose faces are ramps of width ramp_width (2 mm as authored; 0.2 mm is
// the 10x steeper variant), a tetrahedral wedge of half-angle wedge_half_angle (obstacle_kind 1),
// or a vertical-faced wedge (obstacle_kind 2: a frustum on a triangle, apex upslope, faces as
// ramp_width ramps), the wall of the oblique-shock case.
// The upslope end is an "inflow" boundary, the downslope end "outflow".
DefineConstant[
  chute_length = {1.0, Name "chute_length"},
  chute_width = {0.5, Name "chute_width"},
  obstacle_kind = {0, Name "obstacle_kind"},
  obstacle_x = {0.5, Name "obstacle_x"},          // block centre or wedge apex [m]
  obstacle_height = {0.06, Name "obstacle_height"},
  block_size = {0.1, Name "block_size"},          // block length and width [m]
  ramp_width = {0.002, Name "ramp_width"},
  wedge_half_angle = {20, Name "wedge_half_angle"},  // degrees
  wedge_length = {0.2, Name "wedge_length"},
  size_far = {0.02, Name "size_far"},
  size_near = {0.005, Name "size_near"},
  refine_distance = {0.05, Name "refine_distance"}
];
Include "lib/obstacles.geo";
upper_end_inflow = 1;
If (obstacle_kind == 0)
  block_x = obstacle_x; block_y = 0; block_length = block_size; block_width = block_size; block_angle = 0;
  Call ObstacleBlock;
ElseIf (obstacle_kind == 2)
  ob_t = Tan(wedge_half_angle * Pi / 180);
  top_x[] = {obstacle_x, obstacle_x + wedge_length, obstacle_x + wedge_length};
  top_y[] = {0, -wedge_length * ob_t, wedge_length * ob_t};
  Call ObstacleFrustum;
Else
  wedge_apex_x = obstacle_x; wedge_y = 0; wedge_base_length = wedge_length;
  wedge_back_width = 2 * wedge_length * Tan(wedge_half_angle * Pi / 180);
  wedge_back_ramp = 0.01;
  Call ObstacleWedge;
EndIf
Call ChuteWithObstacles;
