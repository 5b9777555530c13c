// The plugin entry point: `plugin load libtamp_lammps_plugin.so` in a LAMMPS built with the PLUGIN
// package registers pair_style tamp, fix tamp/wall and fix tamp/carry (docs/lammps.md).
#include "lammpsplugin.h"
#include "tamp_styles.h"
#include "version.h"

using namespace LAMMPS_NS;

extern "C" void lammpsplugin_init(void* lmp, void* handle, void* regfunc) {
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = "pair";
  plugin.name = "tamp";
  plugin.info = "tamp contact laws (Hertz-Mindlin, JKR, EEPA, Luding, So et al., Storakers, "
                "tabulated) from a tamp case file";
  plugin.author = "the tamp developers";
  plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1*>(&create_pair_tamp);
  plugin.handle = handle;
  reinterpret_cast<lammpsplugin_regfunc>(regfunc)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "tamp/wall";
  plugin.info = "die walls (plane, cylinder) with tamp's contact laws";
  plugin.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&create_fix_tamp_wall);
  reinterpret_cast<lammpsplugin_regfunc>(regfunc)(&plugin, lmp);

  plugin.name = "tamp/carry";
  plugin.info = "the last step's forces carried into the next run, as tamp's stages go on";
  plugin.creator.v2 = reinterpret_cast<lammpsplugin_factory2*>(&create_fix_tamp_carry);
  reinterpret_cast<lammpsplugin_regfunc>(regfunc)(&plugin, lmp);
}
