#define SCJAM_THRUST_RUN_NAME run_thrust_omp
#define SCJAM_THRUST_RESPOND_NAME respond_thrust_omp
#include "run_thrust.inc"
