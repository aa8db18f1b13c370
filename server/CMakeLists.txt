# roboemu_server_lib: gRPC services, job manager, store. roboemu-server: main.
add_library(roboemu_server_lib
  active_calls.cc
  auth.cc
  curve_writer.cc
  default_train.cc
  emulators_service.cc
  health_service.cc
  in_memory_job_store.cc
  job_manager.cc
  log.cc
  model_record_builder.cc
  model_registry.cc
  page_tokens.cc
  record_views.cc
  resolved_job.cc
  rpc_log_interceptor.cc
  server.cc
  server_flags.cc
  server_status.cc
  simulator_service.cc
  sqlite_job_store.cc
  trainer_service.cc)
target_link_libraries(roboemu_server_lib PUBLIC
  roboemu_api roboemu_core roboemu_proto
  gRPC::grpc++ gRPC::grpc++_reflection protobuf::libprotobuf SQLite::SQLite3
  absl::status absl::statusor absl::strings absl::str_format
  absl::synchronization absl::time absl::flat_hash_map)

# ServerStatus reports it.
target_compile_definitions(roboemu_server_lib PRIVATE
  ROBOEMU_VERSION="${PROJECT_VERSION}")

add_executable(roboemu-server main.cc)
target_link_libraries(roboemu-server PRIVATE roboemu_server_lib)

foreach(name auth curve_writer emulators_service job_manager log
    model_record_builder page_tokens record_views resolved_job server
    server_flags simulator_service sqlite_job_store trainer_service)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    roboemu_add_test(server_${name}_test SOURCES ${name}_test.cc
      LIBS roboemu_server_lib roboemu_testing)
  endif()
endforeach()
