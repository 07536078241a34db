find_package(GTest REQUIRED)
include(GoogleTest)

set(WBMPPI_TEST_DEFS
  WBMPPI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WBMPPI_CLI="$<TARGET_FILE:wbmppi_cli>")

# wbmppi_add_test: a GoogleTest executable with its LABELS, SOURCES, extra LIBS and ctest PROPS.
function(wbmppi_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS;PROPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${WBMPPI_WARNINGS})
  target_compile_definitions(${name} PRIVATE ${WBMPPI_TEST_DEFS})
  target_link_libraries(${name} PRIVATE wbmppi ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ${T_PROPS} DISCOVERY_TIMEOUT 60)
endfunction()

wbmppi_add_test(interpolation_test LABELS unit SOURCES interpolation_test.cc)
wbmppi_add_test(noise_test LABELS unit SOURCES noise_test.cc)
wbmppi_add_test(thread_pool_test LABELS unit SOURCES thread_pool_test.cc)
wbmppi_add_test(mppi_planner_test LABELS unit
                SOURCES mppi_planner_test.cc alloc_counter.cc test_models.cc)
wbmppi_add_test(planners_test LABELS unit
                SOURCES planners_test.cc alloc_counter.cc test_models.cc)
wbmppi_add_test(feedforward_test LABELS unit
                SOURCES feedforward_test.cc alloc_counter.cc test_models.cc)
wbmppi_add_test(rollout_engine_test LABELS unit
                SOURCES rollout_engine_test.cc test_models.cc)
wbmppi_add_test(time_budget_test LABELS unit
                SOURCES time_budget_test.cc alloc_counter.cc test_models.cc)
wbmppi_add_test(robust_rollouts_test LABELS unit
                SOURCES robust_rollouts_test.cc alloc_counter.cc test_models.cc)
wbmppi_add_test(gait_test LABELS unit SOURCES gait_test.cc)
wbmppi_add_test(walk_task_test LABELS unit SOURCES walk_task_test.cc alloc_counter.cc)
wbmppi_add_test(manipulation_task_test LABELS unit SOURCES manipulation_task_test.cc alloc_counter.cc)
wbmppi_add_test(robots_test LABELS unit SOURCES robots_test.cc)
wbmppi_add_test(config_test LABELS unit SOURCES config_test.cc)
# Real time (wall-clock loops, progress toward a goal): run alone, like the other real-time tests.
wbmppi_add_test(realtime_runner_test LABELS unit SOURCES realtime_runner_test.cc
                PROPS RUN_SERIAL TRUE)
wbmppi_add_test(plant_loop_test LABELS unit SOURCES plant_loop_test.cc)
wbmppi_add_test(scene_test LABELS unit SOURCES scene_test.cc)
wbmppi_add_test(state_estimator_test LABELS unit SOURCES state_estimator_test.cc alloc_counter.cc)
wbmppi_add_test(model_identifier_test LABELS unit SOURCES model_identifier_test.cc alloc_counter.cc)
wbmppi_add_test(success_predicates_test LABELS unit SOURCES success_predicates_test.cc test_models.cc)
wbmppi_add_test(cli_test LABELS integration SOURCES cli_test.cc)
add_dependencies(cli_test wbmppi_cli)
wbmppi_add_test(walk_closed_loop_test LABELS closed_loop SOURCES walk_closed_loop_test.cc)
wbmppi_add_test(task_closed_loop_test LABELS closed_loop SOURCES task_closed_loop_test.cc)
wbmppi_add_test(safety_test LABELS unit SOURCES safety_test.cc)
wbmppi_add_test(messages_test LABELS unit SOURCES messages_test.cc test_models.cc LIBS wbmppi_bridge)
# Two processes over LCM in a private network namespace, in real time: run alone.
wbmppi_add_test(bridge_test LABELS integration SOURCES bridge_test.cc
                LIBS wbmppi_bridge nlohmann_json::nlohmann_json CycloneDDS::ddsc
                PROPS RUN_SERIAL TRUE TIMEOUT 150)
target_include_directories(bridge_test PRIVATE ${CMAKE_BINARY_DIR})  # ros2_msgs.h (idlc)
add_dependencies(bridge_test wbmppi_cli)
wbmppi_add_test(ros1_transport_test LABELS unit SOURCES ros1_transport_test.cc test_models.cc
                LIBS wbmppi_bridge)
# The ROS 1 transport's two nodes with a roscore the test starts (private netns); rostopic reads
# and writes beside them.
wbmppi_add_test(ros1_bridge_test LABELS integration SOURCES ros1_bridge_test.cc
                LIBS nlohmann_json::nlohmann_json PROPS RUN_SERIAL TRUE TIMEOUT 200)
add_dependencies(ros1_bridge_test wbmppi_cli)
add_test(NAME Ros1MsgsTest.Md5SumsEqualTheDriversPublishedOnes
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/ros1_msgs_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(Ros1MsgsTest.Md5SumsEqualTheDriversPublishedOnes PROPERTIES
                     LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 60)
wbmppi_add_test(sweep_test LABELS integration SOURCES sweep_test.cc)
add_dependencies(sweep_test wbmppi_cli)
wbmppi_add_test(slurm_array_test LABELS unit
                SOURCES slurm_array_test.cc ${PROJECT_SOURCE_DIR}/apps/slurm_array.cc
                        ${PROJECT_SOURCE_DIR}/apps/progress_line.cc
                        ${PROJECT_SOURCE_DIR}/apps/child_process.cc)
wbmppi_add_test(ode_world_test LABELS unit SOURCES ode_world_test.cc)
wbmppi_add_test(render_test LABELS integration SOURCES render_test.cc LIBS wbmppi_render)
add_dependencies(render_test wbmppi_cli)
# Real time (wall-clock loops): run alone.
wbmppi_add_test(live_session_test LABELS integration SOURCES live_session_test.cc
                LIBS nlohmann_json::nlohmann_json PROPS RUN_SERIAL TRUE)
add_dependencies(live_session_test wbmppi_cli)
wbmppi_add_test(simulated_plant_test LABELS unit SOURCES simulated_plant_test.cc)
wbmppi_add_test(perturbation_test LABELS unit SOURCES perturbation_test.cc)
wbmppi_add_test(contact_pairs_test LABELS unit SOURCES contact_pairs_test.cc)
wbmppi_add_test(box_collision_filter_test LABELS unit SOURCES box_collision_filter_test.cc)
wbmppi_add_test(height_field_contact_test LABELS unit
                SOURCES height_field_contact_test.cc test_models.cc alloc_counter.cc)
wbmppi_add_test(state_map_test LABELS unit SOURCES state_map_test.cc alloc_counter.cc)
wbmppi_add_test(log_reader_test LABELS unit SOURCES log_reader_test.cc)
wbmppi_add_test(step_profile_test LABELS unit SOURCES step_profile_test.cc test_models.cc)
wbmppi_add_test(state_predictor_test LABELS unit SOURCES state_predictor_test.cc test_models.cc)

# Install into a temporary prefix, build examples/cpp against the installed package, run it and the
# installed command outside the source tree.
add_test(NAME InstallTest.ExampleBuildsAgainstTheInstalledPackage
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(InstallTest.ExampleBuildsAgainstTheInstalledPackage PROPERTIES
                     LABELS integration TIMEOUT 600)

# `wbmppi sweep --executor slurm` against a real one-node Slurm (munge, slurmctld, slurmd) started by
# the test in a private network namespace; skipped (77) without root or Debian's slurm-wlm.
add_test(NAME SlurmSweepTest.ACancelledArrayTaskIsRefilledAndResultsMatchLocal
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm_sweep_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(SlurmSweepTest.ACancelledArrayTaskIsRefilledAndResultsMatchLocal PROPERTIES
                     LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 600)

# The module graph and the include check (scripts/module_graph.sh), and a bad include rejected.
add_test(NAME ModuleGraphTest.IncludesFollowTheDeclaredGraphAndABadOneIsRejected
         COMMAND bash ${CMAKE_SOURCE_DIR}/tests/module_graph_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(ModuleGraphTest.IncludesFollowTheDeclaredGraphAndABadOneIsRejected PROPERTIES
                     LABELS unit RUN_SERIAL TRUE TIMEOUT 120)

# The Python module (build/python), by Debian's interpreter.
add_test(NAME PythonTest.BindingsMatchTheCppBehaviour
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/python_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(PythonTest.BindingsMatchTheCppBehaviour PROPERTIES LABELS integration
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python" TIMEOUT 300)
# Unitree's crc and message layout; the DDS transport's two ends in one process (private netns).
wbmppi_add_test(dds_transport_test LABELS unit SOURCES dds_transport_test.cc test_models.cc
                LIBS wbmppi_bridge CycloneDDS::ddsc PROPS RUN_SERIAL TRUE)
target_include_directories(dds_transport_test PRIVATE ${CMAKE_SOURCE_DIR}/src/bridge
                           ${CMAKE_BINARY_DIR})
