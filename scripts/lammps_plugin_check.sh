#!/usr/bin/env bash
# The cluster route of docs/lammps.md, checked on this machine: a LAMMPS of Debian's version built
# from Debian's own source with the PLUGIN package (as a shared library, which `plugin load`
# needs), tamp's plugin module loaded into it with `plugin load`, and the tests of tests/lammps run
# through it instead of the tamp_lammps driver. It builds LAMMPS (about 20 minutes on 2 cores the
# first time), so CI does not run it; CI runs the same tests through the driver.
# usage: scripts/lammps_plugin_check.sh [WORK_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
work=${1:-build/lammps-plugin-check}
source_tree=build/lammps-src
host=build/lammps-plugin-host

LAMMPS_SOURCE_TREE=$source_tree bash scripts/lammps_sdk.sh
if [ ! -x "$host/lmp" ]; then
  # Debian's build: MPI, no exceptions, 32-bit tags (LAMMPS_SMALLBIG, the default), so that the
  # module, compiled against the same headers, fits it. Only PLUGIN among the packages: the
  # granular physics is the module's.
  cmake -S "$source_tree/cmake" -B "$host" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=on \
    -DPKG_PLUGIN=on -DBUILD_MPI=on -DBUILD_OMP=off -DLAMMPS_EXCEPTIONS=off -DWITH_JPEG=off \
    -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=off -DBUILD_TOOLS=off > /dev/null
  cmake --build "$host" --target lmp -j "$(nproc)"
fi
bash scripts/build.sh release
bash scripts/build.sh lammps

export TAMP_LAMMPS_PLUGIN=$PWD/build/lammps/lammps/libtamp_lammps_plugin.so
export LD_LIBRARY_PATH=$PWD/$host${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
mkdir -p "$work"
/usr/bin/python3 tests/lammps/test_contact_curves.py build/release/tamp "$host/lmp" examples \
  "$work/contact_curves"
/usr/bin/python3 tests/lammps/test_die_press.py build/release/tamp "$host/lmp" "$work/die_press"
echo "lammps_plugin_check: OK, the plugin loads into $host/lmp and passes the tests"
