# The mission's progress, published (latched) by vsrrt ros-mission on every stage start and end and on
# every servo image.
Header header
string stage            # calibration, perception, planning, execution, servo, scoring; "" outside them
string state            # waiting (for topics), started, ok, failed (the stage), image (a servo image), done
string status           # the mission's: running, success, or "<stage>: <reason>" (waiting_for_topics: ...)
string message          # the stage's message when it ends
int32 servo_iteration   # the servo image (1-based), 0 outside the servo
float64 servo_error_px  # its mean feature error [px]
float64 elapsed         # wall-clock time since the mission started [s]
