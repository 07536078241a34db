add_executable(planner_bench planner_bench.cc)
target_compile_options(planner_bench PRIVATE ${WBMPPI_WARNINGS})
target_compile_definitions(planner_bench PRIVATE WBMPPI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(planner_bench PRIVATE wbmppi benchmark::benchmark)
