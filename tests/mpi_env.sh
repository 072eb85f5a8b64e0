# Sourced by the scripts that start ldpmp under mpiexec (tests and benches):
# OpenMPI as root in containers, more ranks than cores, one thread a rank;
# under AddressSanitizer full stacks, so that tests/fuzz/lsan.supp can
# recognise OpenMPI's own allocations (its libraries have no frame
# pointers), and OpenMPI's components kept loaded so that they have names.
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
OMPI_MCA_mpi_yield_when_idle=1
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0"
OMPI_MCA_mca_base_component_disable_dlclose=1
export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM OMP_NUM_THREADS \
  OMPI_MCA_mpi_yield_when_idle \
  ASAN_OPTIONS OMPI_MCA_mca_base_component_disable_dlclose
