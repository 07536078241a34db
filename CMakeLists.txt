cmake_minimum_required(VERSION 3.20)
project(wbmppi VERSION 0.1.0 LANGUAGES CXX)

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

set(WBMPPI_WARNINGS -Wall -Wextra)

add_library(wbmppi
  src/config/fields.cc
  src/config/run_config.cc
  src/planner/interpolation.cc
  src/planner/noise.cc
  src/planner/plan.cc
  src/planner/thread_pool.cc
  src/planner/rollout_engine.cc
  src/planner/mppi_planner.cc
  src/task/cost_term.cc
  src/task/gait.cc
  src/task/goal_sequence.cc
  src/task/walk_task.cc
  src/robot/robot_description.cc
  src/estimation/sensors.cc
  src/estimation/state_estimator.cc
  src/loop/control_step.cc
  src/loop/planner_thread.cc
  src/sim/estimation_loop.cc
  src/sim/mujoco_model.cc
  src/sim/mujoco_plant.cc
  src/sim/planning_stack.cc
  src/sim/run_monitor.cc
  src/sim/planner_benchmark.cc
  src/sim/run_log.cc
  src/sim/run_summary.cc
  src/sim/scene.cc
  src/sim/realtime_runner.cc
  src/sim/sync_runner.cc
  src/sim/ode_world.cc
  src/sim/live_session.cc
  src/safety/pd_command.cc
  src/safety/joint_limit_clamp.cc
  src/safety/torque_limit.cc
  src/safety/watchdog.cc
  src/safety/tilt_check.cc
  src/safety/safety_supervisor.cc
  src/sweep/sweep_spec.cc
)
target_include_directories(wbmppi PUBLIC include)
target_compile_options(wbmppi PRIVATE ${WBMPPI_WARNINGS})
target_link_libraries(wbmppi PUBLIC mujoco::mujoco yaml-cpp Threads::Threads Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json ${ODE_LIBRARY})
target_include_directories(wbmppi PRIVATE ${ODE_INCLUDE_DIR})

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

# The robot bridge: LCM messages, controller node and simulated robot node.
add_library(wbmppi_bridge
  src/bridge/messages.cc
  src/bridge/controller_node.cc
  src/bridge/sim_robot_node.cc
)
add_dependencies(wbmppi_bridge wbmppi_lcmtypes)
target_include_directories(wbmppi_bridge PUBLIC include ${WBMPPI_LCM_DIR} ${LCM_INCLUDE_DIR})
target_compile_options(wbmppi_bridge PRIVATE ${WBMPPI_WARNINGS})
target_link_libraries(wbmppi_bridge PUBLIC wbmppi ${LCM_LIBRARY} PRIVATE nlohmann_json::nlohmann_json)

# Headless rendering: MuJoCo's renderer on an OSMesa context (Debian libosmesa6-dev), ffmpeg.
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
# The interactive viewer: GLFW (Debian libglfw3-dev) with the system OpenGL.
find_package(glfw3 REQUIRED)
find_package(OpenGL REQUIRED)
add_library(wbmppi_render
  src/render/offscreen_renderer.cc
  src/render/video_writer.cc
  src/render/run_video.cc
)
target_include_directories(wbmppi_render PUBLIC include)
target_compile_options(wbmppi_render PRIVATE ${WBMPPI_WARNINGS})
target_link_libraries(wbmppi_render PUBLIC wbmppi PRIVATE ${OSMESA_LIBRARY})

add_executable(wbmppi_cli apps/wbmppi_main.cc apps/run_command.cc apps/bench_command.cc
               apps/eval_command.cc apps/bridge_command.cc apps/sweep_command.cc
               apps/child_process.cc apps/plot_command.cc apps/view_command.cc)
set_target_properties(wbmppi_cli PROPERTIES OUTPUT_NAME wbmppi)
target_compile_options(wbmppi_cli PRIVATE ${WBMPPI_WARNINGS})
target_link_libraries(wbmppi_cli PRIVATE wbmppi wbmppi_bridge wbmppi_render CLI11::CLI11 glfw
                      OpenGL::GL nlohmann_json::nlohmann_json)
target_compile_definitions(wbmppi_cli PRIVATE WBMPPI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
