# Benchmarks print numbers; they are never timed unit tests (machines are shared and noisy).
add_executable(bench_pipelines pipeline_cost.cpp)
target_link_libraries(bench_pipelines PRIVATE shadelab_render)

# `shadelab batch` throughput: overlapped vs serial encoding against `render --frames`, peak
# memory over a short and a ten-times-longer turntable, time to the first frame (docs/batch.md).
add_executable(batch_throughput batch_throughput.cpp)
target_link_libraries(batch_throughput PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(batch_throughput PRIVATE SHADELAB_EXE="$<TARGET_FILE:shadelab>"
                                                    SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(batch_throughput shadelab)

# PNG encoding of one frame: OpenImageIO (libpng + zlib) as image_io.cpp used it, against our
# libdeflate encoder (engine/image/png_encoder.h), per level and row filter.
add_executable(png_encode png_encode.cpp)
target_link_libraries(png_encode PRIVATE shadelab_image PkgConfig::OIIO)
