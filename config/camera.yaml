# camera: the robot's camera node (include/yamabico_rl/ros/camera_ros.h, docs/TRACKER.md "The real
# camera"). Loaded into the node's private namespace by launch/camera.launch (robot.launch sets
# source, rate, loop and camera_info_url from its camera_* arguments). A key not listed here is refused.

# --- Where the frames come from -----------------------------------------------------------------------
source: /dev/video0     # /dev/videoN or N (a V4L2 device), a video file (MJPEG AVI always; more with
                        # OpenCV's FFmpeg), a folder of images (png, jpg, bmp, ppm, pgm, tif; name order)
                        # or one image
rate: 5.0               # [Hz] frames published: one per decision (1 / control_period of the policy's
                        # training, 0.2 s); files and folders are read at this pace, a device at its own
                        # and the latest frame published at most this often
loop: true              # files and folders: start again at the end; false: stop after the last frame
                        # (the robot then stops: q_policy's deadline, on_missing_state)

# --- Devices ----------------------------------------------------------------------------------------------
width: 0                # [px] requested capture width; 0 = the device's default
height: 0               # [px] requested capture height; 0 = the device's default
device_fps: 0.0         # [Hz] requested frame rate; 0 = the device's default
fourcc: ""              # requested pixel format, four characters (MJPG, YUYV); empty = the default.
                        # Whatever the device sends, OpenCV hands over BGR (or grey, published as mono8,
                        # which the tracker refuses: the target is found by its colour)
timeout: 1.0            # [s] no frame for this long: ERROR on /diagnostics, and the device is reopened
reopen_period: 1.0      # [s] between attempts to open it again (unplugged, or not there at start)

# --- The images and their camera_info ------------------------------------------------------------------
encoding: bgr8          # bgr8 | rgb8: what colour frames are published as
frame_id: camera_optical_frame  # header.frame_id (z forward, x right, y down; robot_state_publisher's)
camera_name: camera     # camera_info_manager's name; must match the one in the calibration file
camera_info_url: ""     # the calibration (file:///path/camera.yaml, package://pkg/camera.yaml, as written by
                        # camera_calibration); empty: the nominal pinhole of hfov_deg (principal point in
                        # the middle, no distortion). The tracker needs none: it works in image fractions.
hfov_deg: 60.0          # [deg] horizontal field of view of the nominal pinhole (the paper's camera: 60)
