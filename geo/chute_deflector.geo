// Darmstadt chute with a V-shaped deflector pointing upslope, from the obstacle library: a wall
// of thickness wall_thickness along a V with its apex at (apex_x, 0) and arms opening downslope
// at arm_angle to the centre line.
DefineConstant[
  chute_length = {1.915, Name "chute_length"},
  chute_width = {1.1, Name "chute_width"},
  apex_x = {0.650, Name "apex_x"},
  arm_length = {0.200, Name "arm_length"},
  arm_angle = {35, Name "arm_angle"},          // degrees from the centre line
  wall_thickness = {0.010, Name "wall_thickness"},
  wall_height = {0.080, Name "wall_height"},
  ramp_width = {0.002, Name "ramp_width"},
  size_far = {0.012, Name "size_far"},
  size_near = {0.004, Name "size_near"},
  refine_distance = {0.08, Name "refine_distance"}
];
Include "lib/obstacles.geo";
obstacle_height = wall_height;
vee_apex_x = apex_x; vee_y = 0; vee_arm_length = arm_length; vee_arm_angle = arm_angle; vee_thickness = wall_thickness;
Call ObstacleVDeflector;
Call ChuteWithObstacles;
