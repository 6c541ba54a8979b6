#define SCJAM_THRUST_RUN_NAME run_cuda
#include "run_thrust.inc"
