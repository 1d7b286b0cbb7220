// Darmstadt chute with a staggered array of baffles (rows of small blocks), from the obstacle
// library. Rows across the slope, every other row shifted by half a spacing.
DefineConstant[
  chute_length = {1.915, Name "chute_length"},
  chute_width = {1.1, Name "chute_width"},
  first_row_x = {0.600, Name "first_row_x"},     // upslope face of the first row [m]
  rows = {3, Name "rows"},
  row_spacing = {0.080, Name "row_spacing"},     // downslope, face to face [m]
  baffles_per_row = {4, Name "baffles_per_row"},
  baffle_spacing = {0.120, Name "baffle_spacing"}, // cross-slope, centre to centre [m]
  baffle_size = {0.040, Name "baffle_size"},     // square top, side [m]
  baffle_height = {0.060, Name "baffle_height"},
  ramp_width = {0.002, Name "ramp_width"},
  size_far = {0.012, Name "size_far"},
  size_near = {0.004, Name "size_near"},
  refine_distance = {0.08, Name "refine_distance"}
];
Include "lib/obstacles.geo";
obstacle_height = baffle_height;
baffle_first_x = first_row_x; baffle_rows = rows; baffle_row_spacing = row_spacing;
baffle_per_row = baffles_per_row;
Call ObstacleBaffleArray;
Call ChuteWithObstacles;
