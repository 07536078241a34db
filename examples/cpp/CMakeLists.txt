# Plans one iteration of a wbmppi config, built against an installed wbmppi (not the build tree):
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-example && build-example/plan_once <prefix>/share/wbmppi/configs/walk.yaml
cmake_minimum_required(VERSION 3.20)
project(wbmppi_plan_once LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(wbmppi CONFIG REQUIRED)
add_executable(plan_once plan_once.cc)
target_link_libraries(plan_once PRIVATE wbmppi::wbmppi)
