# A joint command to one of Baxter's limbs (/robot/limb/<side>/joint_command), as the Baxter SDK
# defines it: the same fields and constants, so its MD5 sum is the SDK's and a real Baxter takes it.
# vsrrt sends POSITION_MODE only: command[i] is the position [rad] of joint names[i].
int32 mode
float64[] command
string[]  names

int32 POSITION_MODE=1
int32 VELOCITY_MODE=2
int32 TORQUE_MODE=3
int32 RAW_POSITION_MODE=4
