cmake_minimum_required(VERSION 3.20)
project(wbmppi VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WBMPPI_SANITIZE "Sanitizers: address (ASan+UBSan) or thread (TSan); empty for none" "")
if(WBMPPI_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
elseif(WBMPPI_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -g)
  add_link_options(-fsanitize=thread)
endif()

find_package(mujoco REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Debian's lcm.pc requires glib's -dev packages; only the library and headers are needed here.
find_library(LCM_LIBRARY lcm REQUIRED)
find_library(ODE_LIBRARY ode REQUIRED)  # Debian libode-dev, double precision
find_path(ODE_INCLUDE_DIR ode/ode.h REQUIRED)
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(CycloneDDS REQUIRED)  # Debian cyclonedds-dev (the C API) + cyclonedds-tools (idlc)
# ROS 1 (Debian ros-core-dev: roscpp; python3-gencpp generates unitree_legged_msgs from ros/):
# the ros1 transport. Without it the build goes on and bridge.transport: ros1 is refused.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROSCPP IMPORTED_TARGET roscpp)
find_program(ROS1_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with genmsg
find_program(GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
if(ROSCPP_FOUND AND ROS1_PYTHON AND GENCPP AND EXISTS /usr/lib/genpy/genmsg_py.py AND EXISTS /usr/include/tf2_msgs/TFMessage.h
   AND EXISTS /usr/include/visualization_msgs/MarkerArray.h)
  set(WBMPPI_ROS1 ON)
else()
  set(WBMPPI_ROS1 OFF)
  message(STATUS "ROS 1 (ros-core-dev, python3-gencpp, libtf2-msgs-dev, libvisualization-msgs-dev) "
                 "not found: no ros1 transport")
endif()

set(WBMPPI_WARNINGS -Wall -Wextra)

# Installed binaries find the installed libraries beside them (cmake --install build --prefix P).
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# One shared library per module (folder). Each is linked with --no-undefined against only the
# modules it declares, so a call into an undeclared module fails the build: the module rules in
# docs/ARCHITECTURE.md are checked by the linker. `cmake --graphviz` draws the graph.
function(wbmppi_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(wbmppi_${name} SHARED ${M_SOURCES})
  target_link_options(wbmppi_${name} PRIVATE -Wl,--no-undefined)
  target_include_directories(wbmppi_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_property(GLOBAL APPEND PROPERTY WBMPPI_MODULES wbmppi_${name})
  target_compile_options(wbmppi_${name} PRIVATE ${WBMPPI_WARNINGS})
  target_link_libraries(wbmppi_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
endfunction()

wbmppi_module(config SOURCES src/config/fields.cc DEPS yaml-cpp)
wbmppi_module(robot SOURCES src/robot/robot_description.cc src/robot/model_names.cc DEPS wbmppi_config mujoco::mujoco)
wbmppi_module(planner
  SOURCES src/planner/interpolation.cc src/planner/noise.cc src/planner/plan.cc
          src/planner/thread_pool.cc src/planner/rollout_engine.cc src/planner/sampling_planner.cc
          src/planner/mppi_planner.cc src/planner/predictive_sampling.cc src/planner/cem_planner.cc
          src/planner/annealed_mppi.cc src/planner/planner.cc
  DEPS wbmppi_config mujoco::mujoco Threads::Threads PRIVATE_DEPS Eigen3::Eigen)
wbmppi_module(task
  SOURCES src/task/cost_term.cc src/task/gait.cc src/task/goal_sequence.cc src/task/walk_residual.cc
          src/task/body_terms.cc src/task/leg_terms.cc src/task/box_terms.cc
          src/task/terrain_probe.cc src/task/walk_task.cc src/task/task_registry.cc
          src/task/manipulation_task.cc
  DEPS wbmppi_robot wbmppi_config mujoco::mujoco)
wbmppi_module(estimation
  SOURCES src/estimation/sensors.cc src/estimation/state_estimator.cc
  DEPS wbmppi_robot wbmppi_planner Eigen3::Eigen)
wbmppi_module(safety
  SOURCES src/safety/pd_command.cc src/safety/joint_limit_clamp.cc src/safety/torque_limit.cc
          src/safety/watchdog.cc src/safety/tilt_check.cc src/safety/safety_supervisor.cc
  DEPS wbmppi_robot wbmppi_config mujoco::mujoco)
wbmppi_module(plant
  SOURCES src/plant/mujoco_model.cc src/plant/scene.cc src/plant/state_map.cc src/plant/simulated_plant.cc src/plant/perturbation.cc
          src/plant/contact_pairs.cc src/plant/height_field_contact.cc src/plant/box_collision_filter.cc
          src/plant/ode_world.cc
  DEPS wbmppi_robot wbmppi_planner wbmppi_safety PRIVATE_DEPS ${ODE_LIBRARY})
target_include_directories(wbmppi_plant PRIVATE ${ODE_INCLUDE_DIR})
wbmppi_module(identify
  SOURCES src/identify/identify_config.cc src/identify/parameter_writer.cc
          src/identify/model_identifier.cc
  DEPS wbmppi_plant wbmppi_planner wbmppi_config mujoco::mujoco PRIVATE_DEPS Eigen3::Eigen)
wbmppi_module(eval
  SOURCES src/eval/run_log.cc src/eval/log_reader.cc src/eval/run_monitor.cc src/eval/run_summary.cc
          src/eval/success_predicates.cc
          src/eval/planner_benchmark.cc src/eval/step_profile.cc
  DEPS wbmppi_plant wbmppi_task wbmppi_planner PRIVATE_DEPS nlohmann_json::nlohmann_json)
wbmppi_module(run_config SOURCES src/config/run_config.cc
  DEPS wbmppi_task wbmppi_estimation wbmppi_identify wbmppi_planner wbmppi_plant wbmppi_eval
       wbmppi_config Eigen3::Eigen)
wbmppi_module(loop
  SOURCES src/loop/control_step.cc src/loop/planner_thread.cc src/loop/planning_stack.cc
          src/loop/estimation_loop.cc src/loop/closed_loop.cc src/loop/closed_loop_cost.cc
          src/loop/live_session.cc src/loop/state_predictor.cc
          src/loop/identified_planner_model.cc src/loop/epoch_planner.cc src/loop/plant_loop.cc
  DEPS wbmppi_eval wbmppi_plant wbmppi_estimation wbmppi_identify wbmppi_task wbmppi_planner
       wbmppi_run_config)
wbmppi_module(sweep SOURCES src/sweep/sweep_spec.cc DEPS wbmppi_run_config)

# Everything above, for the command and the tests.
add_library(wbmppi INTERFACE)
target_link_libraries(wbmppi INTERFACE wbmppi_loop wbmppi_sweep wbmppi_safety)

# LCM message types (lcm/*.lcm) -> C++ headers in the build tree, generated at build time.
file(GLOB WBMPPI_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lcm/*.lcm)
set(WBMPPI_LCM_DIR ${CMAKE_BINARY_DIR}/lcmtypes)
set(WBMPPI_LCM_HEADERS)
foreach(type ${WBMPPI_LCM_TYPES})
  get_filename_component(name ${type} NAME_WE)
  list(APPEND WBMPPI_LCM_HEADERS ${WBMPPI_LCM_DIR}/${name}.hpp)
endforeach()
add_custom_command(OUTPUT ${WBMPPI_LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${WBMPPI_LCM_DIR} ${WBMPPI_LCM_TYPES}
  DEPENDS ${WBMPPI_LCM_TYPES} COMMENT "lcm-gen: LCM message types")
add_custom_target(wbmppi_lcmtypes DEPENDS ${WBMPPI_LCM_HEADERS})

# DDS message types (idl/*.idl) -> C types and descriptors in the build tree, by Cyclone's idlc.
idlc_generate(TARGET wbmppi_ddstypes DEFAULT_EXTENSIBILITY final
              FILES ${CMAKE_SOURCE_DIR}/idl/unitree_go.idl ${CMAKE_SOURCE_DIR}/idl/unitree_hg.idl
                    ${CMAKE_SOURCE_DIR}/idl/ros2_msgs.idl)

# ROS 1 message types (ros/unitree_legged_msgs/msg/*.msg) -> C++ headers by Debian's gencpp.
set(WBMPPI_ROS1_SOURCES src/bridge/ros1_none.cc)
set(WBMPPI_ROS1_LIBS)
if(WBMPPI_ROS1)
  file(GLOB WBMPPI_ROS1_MSGS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/ros/unitree_legged_msgs/msg/*.msg)
  set(WBMPPI_ROS1_DIR ${CMAKE_BINARY_DIR}/ros1msgs)
  set(WBMPPI_ROS1_HEADERS)
  foreach(msg ${WBMPPI_ROS1_MSGS})
    get_filename_component(name ${msg} NAME_WE)
    set(header ${WBMPPI_ROS1_DIR}/unitree_legged_msgs/${name}.h)
    list(APPEND WBMPPI_ROS1_HEADERS ${header})
    add_custom_command(OUTPUT ${header}
      COMMAND ${ROS1_PYTHON} ${GENCPP} ${msg} -p unitree_legged_msgs
              -o ${WBMPPI_ROS1_DIR}/unitree_legged_msgs
              -I unitree_legged_msgs:${CMAKE_SOURCE_DIR}/ros/unitree_legged_msgs/msg
              -e /usr/share/gencpp
      DEPENDS ${WBMPPI_ROS1_MSGS} COMMENT "gencpp: unitree_legged_msgs/${name}")
  endforeach()
  # And the Python module (genpy), for ROS's own tools: with build/ros1py on PYTHONPATH and ros/
  # on ROS_PACKAGE_PATH, `rostopic echo low_cmd` and `rosmsg md5` know unitree_legged_msgs.
  set(WBMPPI_ROS1_PY ${CMAKE_BINARY_DIR}/ros1py/unitree_legged_msgs)
  add_custom_command(OUTPUT ${WBMPPI_ROS1_PY}/msg/__init__.py
    COMMAND ${ROS1_PYTHON} /usr/lib/genpy/genmsg_py.py -p unitree_legged_msgs -o ${WBMPPI_ROS1_PY}/msg
            -Iunitree_legged_msgs:${CMAKE_SOURCE_DIR}/ros/unitree_legged_msgs/msg ${WBMPPI_ROS1_MSGS}
    COMMAND ${ROS1_PYTHON} /usr/lib/genpy/genmsg_py.py --initpy -p unitree_legged_msgs
            -o ${WBMPPI_ROS1_PY}/msg
    COMMAND ${CMAKE_COMMAND} -E touch ${WBMPPI_ROS1_PY}/__init__.py
    DEPENDS ${WBMPPI_ROS1_MSGS} COMMENT "genpy: unitree_legged_msgs")
  add_custom_target(wbmppi_ros1msgs DEPENDS ${WBMPPI_ROS1_HEADERS} ${WBMPPI_ROS1_PY}/msg/__init__.py)
  set(WBMPPI_ROS1_SOURCES src/bridge/ros1_node.cc src/bridge/ros1_transport.cc)
  set(WBMPPI_ROS1_LIBS PkgConfig::ROSCPP)
  # roscpp's generated messages use std::allocator<void>::rebind, which C++20 removed.
  set_source_files_properties(${WBMPPI_ROS1_SOURCES} PROPERTIES COMPILE_OPTIONS -std=c++17)
endif()

# The robot bridge: LCM, DDS and ROS 1 transports, controller node and simulated robot node.
wbmppi_module(bridge
  SOURCES src/bridge/messages.cc src/bridge/lcm_transport.cc src/bridge/controller_node.cc
          src/bridge/sim_robot_node.cc src/bridge/dds_endpoints.cc src/bridge/dds_transport.cc
          src/bridge/ros2_control_transport.cc src/bridge/joint_bounds.cc
          src/bridge/unitree_messages.cc src/bridge/status_fields.cc ${WBMPPI_ROS1_SOURCES}
  DEPS wbmppi_loop wbmppi_eval wbmppi_safety wbmppi_estimation wbmppi_identify wbmppi_plant
       ${LCM_LIBRARY}
  PRIVATE_DEPS nlohmann_json::nlohmann_json CycloneDDS::ddsc wbmppi_ddstypes ${WBMPPI_ROS1_LIBS})
add_dependencies(wbmppi_bridge wbmppi_lcmtypes)
if(WBMPPI_ROS1)
  add_dependencies(wbmppi_bridge wbmppi_ros1msgs)
  target_include_directories(wbmppi_bridge SYSTEM PRIVATE ${WBMPPI_ROS1_DIR})
endif()
# Debian's lcm-cpp (1.3.1) subscriptions fail UBSan's vptr check and then crash in their callback
# (reproduced with a ten-line program: subscribe, publish on memq://, handle); every other UB check
# stays on for the bridge.
if(WBMPPI_SANITIZE STREQUAL "address")
  target_compile_options(wbmppi_bridge PRIVATE -fno-sanitize=vptr)
endif()
target_include_directories(wbmppi_bridge PUBLIC $<BUILD_INTERFACE:${WBMPPI_LCM_DIR}>
                           $<BUILD_INTERFACE:${LCM_INCLUDE_DIR}>)

# Headless rendering: MuJoCo's renderer on an OSMesa context (Debian libosmesa6-dev), ffmpeg.
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
# The interactive viewer: GLFW (Debian libglfw3-dev) with the system OpenGL.
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
wbmppi_module(render
  SOURCES src/render/offscreen_renderer.cc src/render/video_writer.cc src/render/run_video.cc
  DEPS wbmppi_eval wbmppi_plant wbmppi_run_config PRIVATE_DEPS ${OSMESA_LIBRARY})

add_executable(wbmppi_cli apps/wbmppi_main.cc apps/run_command.cc apps/bench_command.cc
               apps/eval_command.cc apps/bridge_command.cc apps/sweep_command.cc
               apps/child_process.cc apps/process_pool.cc apps/plot_command.cc apps/view_command.cc
               apps/data_dir.cc apps/progress_line.cc apps/slurm_array.cc)
set_target_properties(wbmppi_cli PROPERTIES OUTPUT_NAME wbmppi)
target_compile_options(wbmppi_cli PRIVATE ${WBMPPI_WARNINGS})
target_link_libraries(wbmppi_cli PRIVATE wbmppi wbmppi_bridge wbmppi_render CLI11::CLI11 glfw
                      OpenGL::GL nlohmann_json::nlohmann_json)
target_compile_definitions(wbmppi_cli PRIVATE WBMPPI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Python bindings (Debian's pybind11-dev, python3-numpy): build/python/wbmppi*.so; installed to
# lib/python3/dist-packages.
# Debian's interpreter (where python3-numpy and python3-matplotlib live), not one found earlier in PATH.
if(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for the bindings")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(wbmppi_python MODULE NO_EXTRAS python/wbmppi_python.cc)
set_target_properties(wbmppi_python PROPERTIES OUTPUT_NAME wbmppi
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                      INSTALL_RPATH "$ORIGIN/../..")
target_link_libraries(wbmppi_python PRIVATE wbmppi)
target_compile_options(wbmppi_python PRIVATE ${WBMPPI_WARNINGS})
install(TARGETS wbmppi_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)

# Install: libraries, public headers, the command, and models/configs/sweeps/plot script under
# share/wbmppi (the installed command finds them beside itself); a CMake package
# (find_package(wbmppi CONFIG) -> wbmppi::wbmppi and wbmppi::<module>), a pkg-config file, and a
# Debian package (cpack -G DEB in build/).
get_property(WBMPPI_MODULE_TARGETS GLOBAL PROPERTY WBMPPI_MODULES)
install(TARGETS ${WBMPPI_MODULE_TARGETS} wbmppi EXPORT wbmppiTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS wbmppi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/wbmppi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY configs models sweeps ros rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/wbmppi)
install(PROGRAMS scripts/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/wbmppi/scripts)
install(EXPORT wbmppiTargets NAMESPACE wbmppi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmppi)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/wbmppiConfig.cmake.in
  ${CMAKE_BINARY_DIR}/wbmppiConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmppi)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/wbmppiConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/wbmppiConfig.cmake ${CMAKE_BINARY_DIR}/wbmppiConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmppi)
list(TRANSFORM WBMPPI_MODULE_TARGETS PREPEND "-l" OUTPUT_VARIABLE WBMPPI_PC_LIBS)
list(JOIN WBMPPI_PC_LIBS " " WBMPPI_PC_LIBS)
configure_file(cmake/wbmppi.pc.in ${CMAKE_BINARY_DIR}/wbmppi.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/wbmppi.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wbmppi)
set(CPACK_PACKAGE_CONTACT "wbmppi developers <wbmppi@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Whole-body MPPI control of legged robots on MuJoCo")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libmujoco2.2.2, libyaml-cpp0.7, liblcm1, libddsc0debian, libode8, libosmesa6, libglfw3, libgl1, ffmpeg, python3, python3-numpy, python3-matplotlib")
if(WBMPPI_ROS1)  # the ros1 transport's roscpp
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", libroscpp4d, librosconsole3d, libroscpp-serialization0d, librostime1d, libxmlrpcpp3d, libcpp-common0d")
endif()
include(CPack)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
