# The yellow target as the target_tracker node saw it in one camera image, and the vision state
# (paper section 4.2.1) it gives. All pixel values are 0 when the target is not visible.
# States: index = position * 3 + size for the 9 seen ones (position 0 left, 1 centre, 2 right;
# size 0 small/far, 1 medium, 2 large/near), 9 lost_left, 10 lost_right
# (include/yamabico_rl/vision/vision_state.h; docs/TRACKER.md).
uint8 STATE_LOST_LEFT = 9
uint8 STATE_LOST_RIGHT = 10
uint8 NUM_STATES = 11

Header header            # the camera image's header (same stamp and frame_id): latency = now - stamp
bool visible             # a blob of the target's colour of at least min_area was found
uint32 image_width       # [px]
uint32 image_height      # [px]
float64 cx               # [px] centroid column: mean of the blob's pixel column indices
float64 cy               # [px] centroid row
int32 bbox_x             # [px] bounding box of the blob's pixels: left column
int32 bbox_y             # [px] top row
int32 bbox_width         # [px]
int32 bbox_height        # [px]
int32 area               # [px] pixels in the blob
int32 size_height        # [px] span of the blob's rows with at least size_min_row_pixels pixels (its height
                         #      without stray noise pixels on top or below; usually bbox_height)
float64 size_measure     # [-] size_height / image_height: the quantity the size state is cut on
float64 cx_norm          # [-] (cx + 0.5) / image_width: 0 left edge, 1 right edge
float64 cy_norm          # [-] (cy + 0.5) / image_height: 0 top edge, 1 bottom edge
float64 area_norm        # [-] area / (image_width * image_height)
float64 bbox_x_norm      # [-] bbox_x / image_width
float64 bbox_y_norm      # [-] bbox_y / image_height
float64 bbox_width_norm  # [-] bbox_width / image_width
float64 bbox_height_norm # [-] bbox_height / image_height
uint8 state              # vision state 0..10
string state_name        # "left_small" ... "right_large", "lost_left", "lost_right"
string position          # "left", "centre", "right"; "" when not visible
string size              # "small", "medium", "large"; "" when not visible
float32 processing_time  # [s] wall time the tracker took on this image
