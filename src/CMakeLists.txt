# libdemix: one library, folders are layers (see docs/architecture.md).
add_library(demix
  demix/analysis/bar_gauges.cpp
  demix/analysis/fragments.cpp
  demix/analysis/strain_fit.cpp
  demix/calibration/bond_calibration.cpp
  demix/calibration/elastic_calibration.cpp
  demix/calibration/stage_setup.cpp
  demix/calibration/strength_calibration.cpp
  demix/calibration/tensile_calibration.cpp
  demix/core/child_process.cpp
  demix/core/error.cpp
  demix/core/exact_sum.cpp
  demix/parallel/communicator.cpp
  demix/parallel/decomposition.cpp
  demix/parallel/partition.cpp
  demix/core/file_write.cpp
  demix/core/stage.cpp
  demix/core/interrupt.cpp
  demix/core/thread_tuner.cpp
  demix/dem/cohesive_links.cpp
  demix/dem/contacts.cpp
  demix/dem/laws/brittle_link.cpp
  demix/dem/laws/concrete_link.cpp
  demix/dem/laws/elastic_link.cpp
  demix/dem/link_laws.cpp
  demix/dem/particles.cpp
  demix/dem/time_step.cpp
  demix/fem/bar_contact.cpp
  demix/fem/beam.cpp
  demix/fem/fe_archive.cpp
  demix/fem/fe_model.cpp
  demix/fem/material.cpp
  demix/fem/solid.cpp
  demix/coupling/bond_law.cpp
  demix/coupling/bond_links.cpp
  demix/coupling/fe_contact.cpp
  demix/coupling/fe_setup.cpp
  demix/loading/platen.cpp
  demix/loading/settle.cpp
  demix/loading/zones.cpp
  demix/model/model.cpp
  demix/model/spectral_step.cpp
  demix/model/forces/cohesive_links.cpp
  demix/model/forces/bar_contact.cpp
  demix/model/forces/bond.cpp
  demix/model/forces/contacts.cpp
  demix/model/forces/damping.cpp
  demix/model/forces/fe_contact.cpp
  demix/model/forces/fe_internal.cpp
  demix/model/forces/gravity.cpp
  demix/model/forces/platens.cpp
  demix/model/forces/table.cpp
  demix/run/calibration_run.cpp
  demix/run/plot_script.cpp
  demix/run/run.cpp
  demix/run/run_outputs.cpp
  demix/run/run_summary.cpp
  demix/solver/bond_report.cpp
  demix/solver/lab_test.cpp
  demix/solver/scenario_setup.cpp
  demix/solver/time_loop.cpp
  demix/solver/zone_run.cpp
  demix/core/progress.cpp
  demix/geometry/cell_grid.cpp
  demix/geometry/domain.cpp
  demix/geometry/pair_search.cpp
  demix/geometry/primitives.cpp
  demix/geometry/tangent_sphere.cpp
  demix/mesh/gmsh_mesher.cpp
  demix/mesh/tet_mesh.cpp
  demix/packing/metrics.cpp
  demix/packing/resolution.cpp
  demix/packing/size_guard.cpp
  demix/packing/sphere_padder.cpp
  demix/io/assembly_file.cpp
  demix/io/calibration_file.cpp
  demix/io/checkpoint.cpp
  demix/io/scenario.cpp
  demix/io/scenario/calibration.cpp
  demix/io/scenario/dem.cpp
  demix/io/scenario/fem.cpp
  demix/io/scenario/geometry.cpp
  demix/io/scenario/loading.cpp
  demix/io/scenario/material.cpp
  demix/io/scenario/output.cpp
  demix/io/scenario/packing.cpp
  demix/io/summary.cpp
  demix/io/vtk_output.cpp
  demix/io/vtk_series.cpp
  demix/io/output_dir.cpp
)
target_include_directories(demix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(demix PRIVATE ${GMSH_INCLUDE_DIR})
# No math function of ours reads errno: sqrt is then one instruction,
# without a branch to the library for negative arguments (the same bits).
target_compile_options(demix PRIVATE -Wall -Wextra -fno-math-errno)
# The link law's vector clones (AVX-512, AVX2) round as the portable code
# does: no FMA contraction; and they may run a division on every lane.
set_source_files_properties(demix/dem/laws/concrete_link.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-trapping-math")
# Eigen 3.4's AVX-512 packets trip a false -Wmaybe-uninitialized in GCC 12.
set_source_files_properties(demix/analysis/strain_fit.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
target_compile_definitions(demix PRIVATE DEMIX_VERSION="${PROJECT_VERSION}")
# Where the plotting scripts are: one file needs it, and only it rebuilds when it moves.
set_source_files_properties(demix/run/plot_script.cpp PROPERTIES
                            COMPILE_DEFINITIONS DEMIX_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(demix
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt PkgConfig::TOMLPP nlohmann_json::nlohmann_json ${GMSH_LIBRARY}
          VTK::CommonCore VTK::CommonDataModel VTK::IOXML PkgConfig::HDF5 ZLIB::ZLIB)
if(DEMIX_USE_OPENMP)
  target_link_libraries(demix PUBLIC OpenMP::OpenMP_CXX)
endif()
if(DEMIX_USE_MPI)
  target_link_libraries(demix PRIVATE MPI::MPI_CXX)
  # Only the communicator sees MPI: no other file includes mpi.h.
  set_source_files_properties(demix/parallel/communicator.cpp PROPERTIES COMPILE_DEFINITIONS DEMIX_WITH_MPI)
endif()
