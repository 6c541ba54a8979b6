#define SCJAM_THRUST_RUN_NAME run_cuda
#define SCJAM_THRUST_RESPOND_NAME respond_cuda
#include "run_thrust.inc"
