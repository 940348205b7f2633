# Tests mirror src/ and plugins/. Labels: unit (seconds), integration (runs the
# formica binary), slow (minutes; run apart with ctest -L slow).
set(FORMICA_TEST_LIBS formica_builtins)

formica_add_test(core_test
  SOURCES core/random_test.cc core/config_test.cc core/diagnostics_test.cc core/world_spec_test.cc core/params_test.cc
          core/stats_test.cc core/parallel_test.cc core/settings_test.cc core/data_dir_test.cc core/schema_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(io_test
  SOURCES core/io_test.cc
  LIBS formica_core LABELS unit)

formica_add_test(grid_test
  SOURCES grid/grid_engine_test.cc grid/determinism_test.cc grid/measured_error_test.cc grid/grid_timing_test.cc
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

# Traces (evaluate --trace): grid and physics runs recorded, results unchanged.
formica_add_test(trace_test
  SOURCES app/trace_test.cc
  LIBS formica_app ZLIB::ZLIB LABELS integration CLI)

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

# Collection as the iAnt did it, the sweep, the drop point and the lab's error profiles (issue 15).
formica_add_test(iant_collection_test
  SOURCES physics/iant_collection_test.cc
  LIBS ${FORMICA_TEST_LIBS} formica_app LABELS unit)

formica_add_test(iant_collection_cli_test
  SOURCES physics/iant_collection_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS integration CLI)

# The iAnt's camera (issue 15): blur, brightness field, resolution (renders at 352 x 288).
formica_add_test(iant_camera_test
  SOURCES physics/iant_camera_test.cc
  LIBS ${FORMICA_TEST_LIBS} formica_render formica_vision LABELS unit render)

formica_add_test(iant_camera_cli_test
  SOURCES physics/iant_camera_cli_test.cc
  LIBS nlohmann_json::nlohmann_json LABELS integration CLI)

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

# Plug-ins loaded at run time (issue 19): tiny plug-in libraries built with the
# package's formica_add_plugin, one per variant of plugin_loading/test_plugin.cc,
# into build/tests/plugin_loading/.
include(${FORMICA_BUILD_PACKAGE_DIR}/formicaPlugin.cmake)
set(FORMICA_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugin_loading)
set(FORMICA_TEST_PLUGINS)
foreach(variant good no_entry api_next duplicate_id throws empty_name duplicate_param nonfinite_range bad_setting eval_throws crash crash_libc crash_raise
        throws_int null_team nan_target bad_layout prints locale no_params)
  string(TOUPPER ${variant} VARIANT)
  formica_add_plugin(formica_test_plugin_${variant} plugin_loading/test_plugin.cc)
  target_compile_definitions(formica_test_plugin_${variant} PRIVATE FORMICA_TEST_PLUGIN_${VARIANT}=1)
  set_target_properties(formica_test_plugin_${variant} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FORMICA_TEST_PLUGIN_DIR})
  list(APPEND FORMICA_TEST_PLUGINS formica_test_plugin_${variant})
endforeach()

formica_add_test(registry_test
  SOURCES plugin_loading/registry_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(plugin_loading_test
  SOURCES plugin_loading/plugin_loading_test.cc
  LIBS GTest::gtest nlohmann_json::nlohmann_json LABELS integration CLI)
add_dependencies(plugin_loading_test ${FORMICA_TEST_PLUGINS})
target_compile_definitions(plugin_loading_test PRIVATE FORMICA_TEST_PLUGIN_DIR="${FORMICA_TEST_PLUGIN_DIR}")
if(FORMICA_MPIEXEC)
  target_compile_definitions(plugin_loading_test PRIVATE FORMICA_MPIEXEC="${FORMICA_MPIEXEC}")
endif()

# Install + out-of-tree build: installs this build into a temporary prefix,
# builds tests/plugin_loading/outside against it with find_package(formica) and
# runs the installed formica with --plugin on it (scripts/test_install_plugin.sh;
# it takes any such project folder).
add_test(NAME install_plugin_test
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/test_install_plugin.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_SOURCE_DIR}/tests/plugin_loading/outside formica_test_outside)
set_tests_properties(install_plugin_test PROPERTIES LABELS integration TIMEOUT 300)

# Installed formica + the out-of-tree examples/ddsa (issue 19): tests/install/.
add_subdirectory(install)

# The iAnt's motion and localisation (issue 15): dead reckoning by time, the motor
# model, the compass, the nest fix (seconds each), and their world keys refused by
# `formica validate`.
formica_add_test(iant_motion_test
  SOURCES physics/iant_motion_test.cc
  LIBS ${FORMICA_TEST_LIBS} LABELS unit)

formica_add_test(iant_motion_cli_test
  SOURCES physics/iant_motion_cli_test.cc
  LIBS GTest::gtest LABELS integration CLI)

# The scripts' statistics and reading (scripts/iant_swap_report.py, issue 17;
# scripts/compare_readings.py): Debian's python3 with python3-scipy (scripts/setup), whatever
# python3 is first on PATH.
find_program(FORMICA_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FORMICA_SYSTEM_PYTHON)
  set(FORMICA_SYSTEM_PYTHON python3)
endif()
add_test(NAME iant_swap_report_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/iant_swap_report_test.py)
add_test(NAME compare_readings_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/compare_readings_test.py)
add_test(NAME plot_profiles_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_profiles_test.py)
# The main job's summary page (scripts/story.py).
add_test(NAME story_test COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/story_test.py)
# The iAnt's chassis mesh is the script's output, closed and wound outward (scripts/make_iant_mesh.py).
add_test(NAME make_iant_mesh_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/make_iant_mesh_test.py)
add_test(NAME per_axis_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/per_axis_test.py)
set_tests_properties(iant_swap_report_test compare_readings_test plot_profiles_test story_test make_iant_mesh_test per_axis_test
  PROPERTIES LABELS unit ENVIRONMENT MPLBACKEND=Agg)

# The replay viewer in headless Chromium (formica view; docs/traces.md): Debian's python3
# with python3-selenium and python3-pil, chromium and chromium-driver (scripts/setup).
add_test(NAME viewer_test
  COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/viewer_test.py $<TARGET_FILE:formica>)
set_tests_properties(viewer_test PROPERTIES LABELS "integration;browser" TIMEOUT 300)

# The grid-then-iAnt route (scripts/evolve_grid_then_iant.sh) at a tiny size: both
# stages, the seeding, a repeat call and a resume.
add_test(NAME evolve_grid_then_iant_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/evolve_grid_then_iant_test.sh $<TARGET_FILE:formica>)
set_tests_properties(evolve_grid_then_iant_test PROPERTIES LABELS "integration;render" TIMEOUT 300)

# The experiment's figures cost only themselves when they fail (scripts/plot_experiment.py).
add_test(NAME plot_experiment_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_experiment_test.sh $<TARGET_FILE:formica>)
set_tests_properties(plot_experiment_test PROPERTIES LABELS "slow" TIMEOUT 300)

# scripts/performance.sh: its refusals, and one whole run of the benches (about a minute).
add_test(NAME performance_script_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/performance_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(performance_script_test PROPERTIES LABELS "slow;render" TIMEOUT 600)

# The Python module (src/python, docs/python.md) under Debian's pytest, one ctest entry per
# file; they import the build tree's package and compare with the formica built here.
if(FORMICA_BUILD_PYTHON)
  foreach(_pyt evaluate evolve controller registry)
    add_test(NAME python_${_pyt}
      COMMAND ${FORMICA_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${_pyt}.py)
    set_tests_properties(python_${_pyt} PROPERTIES LABELS "integration;python" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FORMICA_BIN=$<TARGET_FILE:formica>")
  endforeach()
endif()

# The Python examples (examples/python, the tutorial docs/python.md walks through), run small.
if(FORMICA_BUILD_PYTHON)
  set(_pyex ${PROJECT_SOURCE_DIR}/examples/python)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/examples-out)
  add_test(NAME python_example_random_walk COMMAND ${FORMICA_SYSTEM_PYTHON} ${_pyex}/random_walk.py)
  add_test(NAME python_example_sweep
    COMMAND ${FORMICA_SYSTEM_PYTHON} ${_pyex}/sweep.py --quick --out ${CMAKE_BINARY_DIR}/examples-out/sweep.png)
  add_test(NAME python_example_evolve_controller
    COMMAND ${FORMICA_SYSTEM_PYTHON} ${_pyex}/evolve_controller.py --quick)
  set_tests_properties(python_example_random_walk python_example_sweep python_example_evolve_controller PROPERTIES
    LABELS "integration;python" TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
endif()
if(FORMICA_BUILD_PYTHON)
  add_test(NAME python_docs COMMAND ${FORMICA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_doc.py
                                    ${PROJECT_SOURCE_DIR}/docs/python.md)
  set_tests_properties(python_docs PROPERTIES LABELS "integration;python" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
endif()

# The reality-gap study's script end to end at a toy size (scripts/reality_gap.sh).
add_test(NAME reality_gap_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/reality_gap_test.sh $<TARGET_FILE:formica>)
set_tests_properties(reality_gap_test PROPERTIES LABELS integration TIMEOUT 600 ENVIRONMENT MPLBACKEND=Agg)

# The iAnt swap study's script end to end at a toy size (scripts/iant_swap.sh).
add_test(NAME iant_swap_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/iant_swap_test.sh $<TARGET_FILE:formica>)
set_tests_properties(iant_swap_test PROPERTIES LABELS integration TIMEOUT 900 ENVIRONMENT MPLBACKEND=Agg)

# The key reference docs/world-keys.md is what the declarations print (src/core/schema.h).
add_test(NAME world_keys_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/world_keys_test.sh $<TARGET_FILE:formica>)
set_tests_properties(world_keys_test PROPERTIES LABELS unit TIMEOUT 60)

# Every generation's genomes as parameter files (scripts/generation_genomes.py).
add_test(NAME generation_genomes_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/generation_genomes_test.sh $<TARGET_FILE:formica> ${FORMICA_SYSTEM_PYTHON})
set_tests_properties(generation_genomes_test PROPERTIES LABELS integration TIMEOUT 120)

# The paired comparison in parts and its report (scripts/iant_ga_compare.sh, iant_ga_report.py).
add_test(NAME iant_ga_compare_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/iant_ga_compare_test.sh $<TARGET_FILE:formica> ${FORMICA_SYSTEM_PYTHON})
set_tests_properties(iant_ga_compare_test PROPERTIES LABELS integration TIMEOUT 120)

# The error structure's table (scripts/error_structure.py), its grid rows on 3 layouts.
add_test(NAME error_structure_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/error_structure_test.sh $<TARGET_FILE:formica> ${FORMICA_SYSTEM_PYTHON})
set_tests_properties(error_structure_test PROPERTIES LABELS integration TIMEOUT 120)
