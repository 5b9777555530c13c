# The LAMMPS plugin (docs/lammps.md): pair_style tamp, built against Debian's liblammps and the
# headers of its source package (scripts/lammps_sdk.sh). Off by default: -DTAMP_LAMMPS_PLUGIN=ON.
find_package(MPI REQUIRED COMPONENTS CXX)
set(TAMP_LAMMPS_SDK ${PROJECT_SOURCE_DIR}/build/lammps-sdk CACHE PATH
    "folder of scripts/lammps_sdk.sh: the LAMMPS headers in include/")
if(NOT EXISTS ${TAMP_LAMMPS_SDK}/include/pair.h)
  message(FATAL_ERROR "No LAMMPS headers in ${TAMP_LAMMPS_SDK}/include: run scripts/lammps_sdk.sh")
endif()
find_library(LAMMPS_LIBRARY NAMES lammps REQUIRED)

# tamp's parser and laws, position-independent for the plugin module. The LAMMPS sources below
# see LAMMPS' own bundled fmt (7.x); these see the system's: no file includes both.
set(TAMP_CASE_SOURCES
    io/case_file.cpp io/case_overrides.cpp io/contact_table_reader.cpp io/packing_file.cpp
    io/table_reader.cpp powder/size_distribution.cpp powder/clump.cpp core/units.cpp
    core/table1d.cpp core/diagnostics.cpp)
list(TRANSFORM TAMP_CASE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/src/)
add_library(tamp_case_pic OBJECT ${TAMP_CASE_SOURCES})
set_target_properties(tamp_case_pic PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(tamp_case_pic PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tamp_case_pic PUBLIC fmt::fmt PkgConfig::TOMLPP)
target_compile_options(tamp_case_pic PRIVATE ${TAMP_WARNINGS})

function(tamp_lammps_target target)
  target_include_directories(${target} SYSTEM BEFORE PRIVATE ${TAMP_LAMMPS_SDK}/include)
  target_link_libraries(${target} PRIVATE tamp_case_pic MPI::MPI_CXX)
  # LAMMPS' headers are not warning-clean under our flags; they are included as system headers.
  target_compile_options(${target} PRIVATE ${TAMP_WARNINGS})
endfunction()

# The module for `plugin load` (LAMMPS with the PLUGIN package): LAMMPS' symbols come from the
# executable that loads it.
add_library(tamp_lammps_plugin MODULE pair_tamp.cpp fix_tamp_wall.cpp fix_tamp_carry.cpp
            tamp_plugin.cpp)
tamp_lammps_target(tamp_lammps_plugin)

# The driver for a LAMMPS without PLUGIN (Debian's): liblammps plus the styles, registered.
add_executable(tamp_lammps tamp_lammps.cpp pair_tamp.cpp fix_tamp_wall.cpp fix_tamp_carry.cpp)
tamp_lammps_target(tamp_lammps)
target_link_libraries(tamp_lammps PRIVATE ${LAMMPS_LIBRARY})

# pair_style tamp against tamp's own single-contact lab, for every law. The reference is the
# release build's tamp (scripts/test.sh builds it first).
set(TAMP_REFERENCE_BINARY ${PROJECT_SOURCE_DIR}/build/release/tamp CACHE FILEPATH
    "the tamp executable whose `tamp contact` curves the plugin must reproduce")

add_test(NAME lammps.contact_curves
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/lammps/test_contact_curves.py
                 ${TAMP_REFERENCE_BINARY} $<TARGET_FILE:tamp_lammps> ${PROJECT_SOURCE_DIR}/examples
                 ${CMAKE_CURRENT_BINARY_DIR}/contact_curves)
set_tests_properties(lammps.contact_curves PROPERTIES LABELS lammps TIMEOUT 300)

# The EEPA die press in LAMMPS (fix tamp/wall, `tamp export-lammps`) on 1 and 2 MPI ranks against
# tamp's engine.
add_test(NAME lammps.die_press
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/lammps/test_die_press.py
                 ${TAMP_REFERENCE_BINARY} $<TARGET_FILE:tamp_lammps> ${CMAKE_CURRENT_BINARY_DIR}/die_press)
set_tests_properties(lammps.die_press PROPERTIES LABELS lammps TIMEOUT 600)
