add_executable(planner_bench planner_bench.cc)
target_compile_options(planner_bench PRIVATE ${WBMPPI_WARNINGS})
target_compile_definitions(planner_bench PRIVATE WBMPPI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(planner_bench PRIVATE wbmppi benchmark::benchmark)

# State -> targets round trip over LCM or DDS (docs/DEPLOY.md: run it in a private netns).
add_executable(transport_latency transport_latency.cc)
target_compile_options(transport_latency PRIVATE ${WBMPPI_WARNINGS})
target_compile_definitions(transport_latency PRIVATE WBMPPI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(transport_latency PRIVATE wbmppi wbmppi_bridge)
