# target_tracker: the yellow-blob tracker and the 11 vision states (docs/TRACKER.md).
# Loaded into the node's private namespace by launch/tracker.launch, read by the tools with --config.
# The same keys, ranges and defaults are in include/yamabico_rl/vision/tracker_config.h and
# cfg/Tracker.cfg (dynamic_reconfigure: every key can be changed at run time).
# A key that is not listed here is refused at start-up.

# --- Colour of the target: a box in OpenCV's 8-bit HSV (cv::COLOR_BGR2HSV) ---------------------
# hue 0..179 is degrees / 2 (red 0, yellow 30, green 60, blue 120); saturation and value 0..255.
# A pixel is the target's colour exactly when cvtColor + inRange with these bounds says so.
# The simulator's target is BGR (0, 220, 240): hue 28, saturation 255, value 240; its darker top
# face (0, 180, 200): hue 27. Orange (hue ~15), lime (~40), green (60), the white walls
# (saturation ~0) and the grey floor (saturation ~46) all fall outside.
hue_min: 20          # [0..179] lowest hue (no wrap-around: hue_min <= hue_max)
hue_max: 35          # [0..179] highest hue
sat_min: 100         # [0..255] lowest saturation; keeps pale cream and white out
sat_max: 255         # [0..255] highest saturation
val_min: 70          # [0..255] lowest value (brightness); keeps yellow in shade down to ~30 % light
val_max: 255         # [0..255] highest value

# --- Blob --------------------------------------------------------------------------------------------
min_area: 0.0005     # [-] smallest blob, as a fraction of the image's pixels (10 px at 160x120, 154 px at 640x480)
subsample: 0         # [px] grid step k of the coarse pass: one row in k is scanned, the blob is refined
                     # block by block. 0 = automatic: min(width / 160, height / 120), at least 1
                     # (160x120: 1 = exact full-resolution labelling; 640x480: 4). 1..16 forces it.
size_min_row_pixels: 2  # [px] rows of the blob with fewer pixels do not count for its height (the size
                        # measure), so that a stray noise pixel of the colour touching the target's top or
                        # bottom edge does not make it taller; not applied to blobs narrower than 4x this.
# One target from its pieces: a highlight (bright, unsaturated), an occluder of another colour or JPEG
# blocks split a real camera's target into pieces. Pieces of at least min_area that lie side by side
# (sharing rows) or one above the other (sharing columns), with a gap of at most merge_gap of their
# joint height, are one target; the largest such target wins. Its centre is that of the pieces'
# silhouette with each row filled between its outermost pixels. A separate yellow object farther away
# (or smaller beside it, sharing too few rows) stays out. docs/TRACKER.md, "One target from its pieces".
merge_gap: 0.3       # [-] largest gap as a fraction of the pieces' joint height; 0 = the largest piece
                     # alone and the mean of its pixels (the plain pipeline's answer)
merge_overlap: 0.6   # [-] pieces side by side share at least this fraction of the taller one's rows;
                     # one above the other, of the wider one's columns

# --- Vision state (paper section 4.2.1): 3 positions x 3 sizes + lost left + lost right ------------
# position: the blob centroid's x, normalised to the image width ((cx + 0.5) / width)
position_left_max: 0.3333333333333333   # [-] below: left
position_right_min: 0.6666666666666666  # [-] above: right; in between: centre
# size: the size measure = blob height / image height, which an obstacle cutting the target from
# the side leaves unchanged. With the simulator's camera (60 deg, tilt 10 deg, 0.35 m high) and the
# 0.5 m tall target, 0.36 is about 1.6 m from the camera to the target's surface, 0.70 about 0.8 m.
size_medium_min: 0.36  # [-] from here on: medium (below: small = far)
size_large_min: 0.70   # [-] from here on: large (near)
# lost: when the target is not seen, the side of the image (left or right half) where it was seen
# last; before it was ever seen (and after each episode event), this side.
default_lost_side: left  # left | right
