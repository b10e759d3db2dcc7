add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE ava_sim benchmark::benchmark)
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE ava_reports ava_analysis ava_sim benchmark::benchmark)

# OpenCV's saliency is a comparison for this benchmark only; ava never links it.
find_package(OpenCV QUIET COMPONENTS core imgproc saliency)
if(OpenCV_FOUND)
  add_executable(bench_fov bench_fov.cpp)
  target_link_libraries(bench_fov PRIVATE ava_viz ava_sim benchmark::benchmark ${OpenCV_LIBS})
else()
  message(STATUS "OpenCV saliency not found: bench_fov is not built (apt install libopencv-dev libopencv-contrib-dev)")
endif()
