# Motor command of the two wheels (power wheeled steering), as the paper quantises it.
# Each level is -1 (backward), 0 (stop) or +1 (forward); the wheel speed of a level is a parameter
# of the simulator or base driver. Any other value is refused (dropped with a throttled warning).
int8 BACKWARD = -1
int8 STOP = 0
int8 FORWARD = 1

Header header
int8 left
int8 right
