"""The two routes to run tamp's styles in LAMMPS (docs/lammps.md), for the tests of this folder.

By default the LAMMPS executable the tests are given is tamp_lammps, the driver linked to Debian's
liblammps that registers the styles itself. With TAMP_LAMMPS_PLUGIN set to the path of
libtamp_lammps_plugin.so, the executable is a LAMMPS built with the PLUGIN package (lmp), and
every deck runs behind a `plugin load` of the module (scripts/lammps_plugin_check.sh).
"""
import os
import pathlib

PLUGIN = os.environ.get("TAMP_LAMMPS_PLUGIN")


def deck(folder, name):
    """The name, in `folder`, of the deck to give LAMMPS' -in for the deck `name` there: itself, or
    a copy that loads the plugin first."""
    if not PLUGIN:
        return name
    loaded = pathlib.Path(name).stem + ".plugin.lmp"
    text = (pathlib.Path(folder) / name).read_text()
    (pathlib.Path(folder) / loaded).write_text(f"plugin load {PLUGIN}\n" + text)
    return loaded


def describe():
    return f"LAMMPS with `plugin load {PLUGIN}`" if PLUGIN else "tamp_lammps (the driver)"
