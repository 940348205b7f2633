# Tests mirror src/ and plugins/. Labels: unit (seconds), integration (runs the
# formica binary), slow (minutes; run apart with ctest -L slow).
set(FORMICA_TEST_LIBS formica_builtins)

formica_add_test(core_test
  SOURCES core/random_test.cc core/config_test.cc core/diagnostics_test.cc core/world_spec_test.cc core/params_test.cc
          core/stats_test.cc core/parallel_test.cc core/settings_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(io_test
  SOURCES core/io_test.cc
  LIBS formica_core LABELS unit)

formica_add_test(grid_test
  SOURCES grid/grid_engine_test.cc grid/determinism_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(plugins_test
  SOURCES plugins/cpfa_test.cc plugins/foraging_test.cc plugins/random_walk_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(cli_test
  SOURCES app/cli_test.cc
  LIBS ${FORMICA_TEST_LIBS} nlohmann_json::nlohmann_json LABELS integration CLI)

# Every command's --out and signals (docs/errors.md).
formica_add_test(output_cli_test
  SOURCES app/output_cli_test.cc
  LIBS formica_render LABELS integration CLI)

# Every numeric world key against hostile values (issue 14): loads, a few evaluations
# and a few runs of the binary.
formica_add_test(world_property_test
  SOURCES app/world_property_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS integration CLI)

# Bad input of every kind (issue 14): exit code 2 and where the problem is.
formica_add_test(input_cli_test
  SOURCES app/input_cli_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS integration CLI)

formica_add_test(ga_test
  SOURCES ga/ga_test.cc
  LIBS ${FORMICA_TEST_LIBS} formica_ga LABELS unit)

formica_add_test(experiments_test
  SOURCES experiments/experiment_test.cc experiments/compare_test.cc experiments/calibration_test.cc
  LIBS ${FORMICA_TEST_LIBS} formica_experiments LABELS unit)

formica_add_test(experiment_cli_test
  SOURCES app/experiment_cli_test.cc
  LIBS GTest::gtest LABELS integration CLI)

# The same file's slow part (the paper experiment's quick budget with figures).
formica_add_test(experiment_quick_test
  SOURCES app/experiment_cli_test.cc
  LIBS GTest::gtest LABELS slow CLI)
target_compile_definitions(experiment_quick_test PRIVATE FORMICA_SLOW_TESTS=1)

formica_add_test(urdf_test
  SOURCES physics/urdf_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(physics_test
  SOURCES physics/physics_test.cc
  LIBS ${FORMICA_TEST_LIBS} formica_ga LABELS unit)

# Rendering: label `render` (they skip with a message where no off-screen context can be made).
formica_add_test(render_io_test
  SOURCES render/image_test.cc render/video_test.cc
  LIBS formica_render PkgConfig::LIBAV LABELS unit render)

formica_add_test(mesh_test
  SOURCES render/mesh_test.cc
  LIBS formica_render LABELS unit render)

formica_add_test(render_test
  SOURCES render/render_test.cc
  LIBS formica_render formica_vision LABELS unit render)

formica_add_test(render_cli_test
  SOURCES app/render_cli_test.cc
  LIBS formica_render nlohmann_json::nlohmann_json PkgConfig::LIBAV LABELS integration render CLI)

formica_add_test(detector_test
  SOURCES vision/detector_test.cc
  LIBS formica_render formica_vision LABELS unit render)

# Whole camera-mode evaluations (seconds each): integration, not unit.
formica_add_test(camera_mode_test
  SOURCES physics/camera_mode_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS integration render)

# MPI: the evaluator's wire form (unit) and whole jobs under mpirun (integration).
formica_add_test(mpi_test
  SOURCES ga/mpi_wire_test.cc
  LIBS formica_mpi LABELS unit)

if(FORMICA_MPIEXEC)
  formica_add_test(mpi_cli_test
    SOURCES app/mpi_cli_test.cc
    LIBS formica_render LABELS integration CLI)
  target_compile_definitions(mpi_cli_test PRIVATE FORMICA_MPIEXEC="${FORMICA_MPIEXEC}")
else()
  message(WARNING "mpirun not found (Debian: openmpi-bin): the MPI job tests are not built")
endif()
