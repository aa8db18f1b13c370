# roboemu_core: models, networks, training, thread pool. Eigen and Abseil only:
# no gRPC, Protobuf or SQLite (core_dependency_test), and each layer includes
# only the layers below it (core_layering_test):
#   base/      geometry, random, checksum, status macros, thread pool
#   world/     vehicle, environments, sensors, dynamics          (base)
#   nn/        networks, their weights and batch evaluation     (base)
#   training/  options, trainer, optimizers, checkpoints        (nn, base)
#   emulator/  encodings, pattern sets, presets, emulators      (all above)
#   controller/ controller network, tasks, rollouts, BPTT       (all above)
set(core_layers base world nn training emulator controller)
set(core_sources)
foreach(layer ${core_layers})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cc)
  list(FILTER layer_sources EXCLUDE REGEX "_(test|benchmark)\\.cc$")
  list(APPEND core_sources ${layer_sources})
endforeach()
add_library(roboemu_core ${core_sources})
target_link_libraries(roboemu_core PUBLIC
  Eigen3::Eigen Threads::Threads
  absl::status absl::statusor absl::strings absl::str_format
  absl::synchronization absl::time absl::span absl::flat_hash_map)

# Each layer/foo_test.cc beside the code is one test binary, core_foo_test.
foreach(layer ${core_layers})
  file(GLOB layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cc)
  foreach(test_source ${layer_tests})
    get_filename_component(test_name ${test_source} NAME_WE)
    roboemu_add_test(core_${test_name} SOURCES ${test_source} LIBS roboemu_core)
  endforeach()
endforeach()

add_test(NAME core_dependency_test
  COMMAND sh -c "! grep -rlE '#include [<\"](grpcpp/|grpc/|google/protobuf/|sqlite3\\.h)|\\.pb\\.h' ${CMAKE_CURRENT_SOURCE_DIR}")
add_test(NAME core_layering_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_layers.py
    --root ${PROJECT_SOURCE_DIR})
