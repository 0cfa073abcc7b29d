# Measurements, never pass/fail tests.
# bench_intersectors: Google Benchmark, ns per intersector call and Embree primary rays.
add_executable(bench_intersectors bench_intersectors.cpp)
target_link_libraries(bench_intersectors PRIVATE crossray_accel benchmark::benchmark)

# bench_render: the renderer against a bare Embree loop casting the same rays, 1 and 2
# threads, in one run. It calls Embree directly to measure Embree alone; the renderer itself
# keeps every rtc* call in src/accel/embree_accelerator.cpp.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE crossray_trace embree TBB::tbb)

# bench_raster: a million triangles through the raster path (llvmpipe) with a shadow map; the
# one-time costs apart from a frame's, 1 and 2 llvmpipe threads (one process each).
add_executable(bench_raster bench_raster.cpp)
target_link_libraries(bench_raster PRIVATE crossray_raster)
