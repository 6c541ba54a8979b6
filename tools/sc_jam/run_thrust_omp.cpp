#define SCJAM_THRUST_RUN_NAME run_thrust_omp
#include "run_thrust.inc"
