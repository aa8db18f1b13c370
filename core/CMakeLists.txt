# roboemu_core: models, networks, training, thread pool. Eigen and Abseil only:
# no gRPC, Protobuf or SQLite (enforced by core_dependency_test below).
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER core_sources EXCLUDE REGEX "_(test|benchmark)\\.cc$")
add_library(roboemu_core ${core_sources})
target_link_libraries(roboemu_core PUBLIC
  Eigen3::Eigen Threads::Threads
  absl::status absl::statusor absl::strings absl::str_format
  absl::synchronization absl::time absl::span absl::flat_hash_map)

# Each foo_test.cc beside the code is one test binary.
file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_source ${core_tests})
  get_filename_component(test_name ${test_source} NAME_WE)
  roboemu_add_test(core_${test_name} SOURCES ${test_source} LIBS roboemu_core)
endforeach()

add_test(NAME core_dependency_test
  COMMAND sh -c "! grep -rlE '#include [<\"](grpcpp/|grpc/|google/protobuf/|sqlite3\\.h)|\\.pb\\.h' ${CMAKE_CURRENT_SOURCE_DIR}")
