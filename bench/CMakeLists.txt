# Benchmarks: ours (Google Benchmark) and the FANN peer. The PyTorch peer is
# a Python script (bench/peers/torch_peer.py); bench/run_training_bench.sh
# runs all three. Nothing here is a test except the bench_smoke test below.
find_package(benchmark CONFIG QUIET)
if(benchmark_FOUND)
  add_executable(roboemu_training_benchmark training_benchmark.cc)
  target_link_libraries(roboemu_training_benchmark PRIVATE
    roboemu_core benchmark::benchmark)

  # Keeps the benchmark code compiling and running: the smallest shape and
  # N, both precisions and thread counts, a few iterations each. It checks
  # that the benchmarks run, never how fast.
  add_test(NAME bench_smoke
    COMMAND roboemu_training_benchmark
      "--benchmark_filter=/3-20-3/N:400(/|$)"
      --benchmark_min_time=0.001)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120)
else()
  message(STATUS "Google Benchmark not found: bench/ benchmarks not built")
endif()

# FANN peer: floatfann (fann_type float) and doublefann (double) builds of
# one source. pkg-config's `fann` names the float library only, so the
# libraries are looked up directly; pkg-config is a fallback for the float one.
find_path(ROBOEMU_FANN_INCLUDE_DIR floatfann.h)
find_library(ROBOEMU_FLOATFANN_LIBRARY NAMES floatfann)
find_library(ROBOEMU_DOUBLEFANN_LIBRARY NAMES doublefann)
if(NOT ROBOEMU_FLOATFANN_LIBRARY)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(ROBOEMU_FANN QUIET IMPORTED_TARGET fann)
  endif()
endif()

if(ROBOEMU_FANN_INCLUDE_DIR AND ROBOEMU_FLOATFANN_LIBRARY)
  add_executable(fann_peer_float peers/fann_peer.cc)
  target_include_directories(fann_peer_float SYSTEM PRIVATE
    ${ROBOEMU_FANN_INCLUDE_DIR})
  target_link_libraries(fann_peer_float PRIVATE ${ROBOEMU_FLOATFANN_LIBRARY} m)
elseif(TARGET PkgConfig::ROBOEMU_FANN)
  add_executable(fann_peer_float peers/fann_peer.cc)
  target_link_libraries(fann_peer_float PRIVATE PkgConfig::ROBOEMU_FANN)
else()
  message(STATUS "FANN not found: fann_peer_float not built")
endif()

if(ROBOEMU_FANN_INCLUDE_DIR AND ROBOEMU_DOUBLEFANN_LIBRARY)
  add_executable(fann_peer_double peers/fann_peer.cc)
  target_compile_definitions(fann_peer_double PRIVATE ROBOEMU_FANN_DOUBLE)
  target_include_directories(fann_peer_double SYSTEM PRIVATE
    ${ROBOEMU_FANN_INCLUDE_DIR})
  target_link_libraries(fann_peer_double PRIVATE
    ${ROBOEMU_DOUBLEFANN_LIBRARY} m)
else()
  message(STATUS "doublefann not found: fann_peer_double not built")
endif()

# Query latency/throughput against a real roboemu-server, from a separate
# client process. Not a test: run it by hand, e.g.
#   build/bench/roboemu_query_benchmark --calls 5000 --batches 50
if(TARGET roboemu-server AND TARGET roboemu_proto)
  add_executable(roboemu_query_benchmark query_benchmark.cc)
  target_link_libraries(roboemu_query_benchmark PRIVATE
    roboemu_client_lib roboemu_core roboemu_proto gRPC::grpc++)
  target_compile_definitions(roboemu_query_benchmark PRIVATE
    ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>")
  add_dependencies(roboemu_query_benchmark roboemu-server)
endif()

# One client process of the load run (bench/run_load_bench.sh starts the
# server, the training jobs and several of these at once). Not a test.
if(TARGET roboemu-server AND TARGET roboemu_proto)
  add_executable(roboemu_load_bench load_bench.cc)
  target_link_libraries(roboemu_load_bench PRIVATE
    roboemu_core roboemu_proto gRPC::grpc++ absl::strings)
endif()

# The client of bench/run_scale_bench.sh: small jobs timed over replicas,
# and curve point latency from the training replica to a watcher on
# another. Not a test.
if(TARGET roboemu-server AND TARGET roboemu_proto)
  add_executable(roboemu_scale_bench scale_bench.cc)
  target_link_libraries(roboemu_scale_bench PRIVATE
    roboemu_api roboemu_proto gRPC::grpc++ absl::strings)
endif()
