# Google Benchmark programs: built by the host preset, run by `./run bench`,
# never as tests. Figures go to docs/performance.md.
# The robots every program measures, compiled once (about a minute per copy).
add_library(hycol_bench_robots STATIC bench_robots.cpp)
target_link_libraries(hycol_bench_robots PUBLIC hycol_host PRIVATE hycol_warnings nlohmann_json::nlohmann_json)
target_compile_definitions(hycol_bench_robots PRIVATE HYCOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(name bench_kinematics bench_collision bench_capsules bench_joint_space)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hycol_bench_robots hycol_host hycol_warnings benchmark::benchmark
    nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE HYCOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The firmware model on the generated tables, against FCL.
if(TARGET hycol_fw_models)
  add_executable(bench_fw_model bench_fw_model.cpp)
  target_link_libraries(bench_fw_model PRIVATE hycol_bench_robots hycol_host hycol_fw_models hycol_warnings benchmark::benchmark
    nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_fw_model PRIVATE HYCOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
