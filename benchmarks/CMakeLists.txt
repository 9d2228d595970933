# Benchmarks print numbers; they are never timed unit tests (machines are shared and noisy).
add_executable(bench_pipelines pipeline_cost.cpp)
target_link_libraries(bench_pipelines PRIVATE shadelab_render)
