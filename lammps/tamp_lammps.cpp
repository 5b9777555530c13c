// tamp_lammps: LAMMPS with tamp's styles, for a LAMMPS without the PLUGIN package (Debian's
// lammps 20220106). It links the distribution's liblammps, registers pair_style tamp and fix
// tamp/wall into the instance's style table before any input is read, and then runs the input like
// `lmp`:
//   tamp_lammps -in deck.lmp [any other LAMMPS command-line option]
//   mpirun -np 2 tamp_lammps -in deck.lmp
#include <mpi.h>

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "tamp_styles.h"

using namespace LAMMPS_NS;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  {
    LAMMPS lmp(argc, argv, MPI_COMM_WORLD);
    (*lmp.force->pair_map)["tamp"] = &create_pair_tamp;
    (*lmp.modify->fix_map)["tamp/wall"] = &create_fix_tamp_wall;
    (*lmp.modify->fix_map)["tamp/carry"] = &create_fix_tamp_carry;
    lmp.input->file();
  }
  MPI_Finalize();
  return 0;
}
