# Google Benchmark programs: built by the host preset, run by `./run bench`,
# never as tests. Figures go to docs/performance.md.
foreach(name bench_kinematics bench_collision bench_capsules bench_joint_space)
  add_executable(${name} ${name}.cpp bench_robots.cpp)
  target_link_libraries(${name} PRIVATE hycol_host hycol_warnings benchmark::benchmark nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE HYCOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
