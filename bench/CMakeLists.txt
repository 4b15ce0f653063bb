find_package(benchmark REQUIRED)
file(GLOB ROCKCUT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${ROCKCUT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE rockcut_studies benchmark::benchmark)
  if(ROCKCUT_RENDER)
    target_link_libraries(${name} PRIVATE rockcut_render)
  endif()
endforeach()

# Peer benchmark against LAMMPS (bench/peers/run.sh): specimen exporter and rockcut timer.
add_executable(peer_bench ${CMAKE_CURRENT_SOURCE_DIR}/peers/peer_bench.cpp)
target_link_libraries(peer_bench PRIVATE rockcut_studies)
