# ROS map_server description of office.pgm (same floor as office.txt).
image: office.pgm
resolution: 0.1
origin: [-2.0, -1.0, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0
