# One reading of the whole sonar ring. ranges[i] is the distance [m] from sonar i's own pose
# (frame sonar_<i>) to the nearest echo, max_range when there is none. angles[i] is the sonar's
# heading [rad] relative to base_link's x axis. The 7 front sonars used for learning are 0..6
# (-90 deg ... +90 deg, right to left); 7..11 look backwards.
Header header
float32[] ranges
float32[] angles
float32 min_range        # [m]
float32 max_range        # [m]
float32 field_of_view    # [rad] full cone angle of one sonar
