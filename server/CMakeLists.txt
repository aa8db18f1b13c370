# roboemu_server_lib: gRPC services, job manager, store. roboemu-server: main.
find_package(PostgreSQL REQUIRED)  # PostgreSQL::PostgreSQL (libpq)
add_library(roboemu_server_lib
  auth.cc
  default_train.cc
  emulators_service.cc
  grpc_status.cc
  in_memory_job_store.cc
  job_manager.cc
  job_store.cc
  job_store_factory.cc
  log.cc
  model_registry.cc
  postgres_connection.cc
  postgres_job_store.cc
  postgres_job_store_sql.cc
  proto_conversions.cc
  rpc_log_interceptor.cc
  server.cc
  server_status.cc
  simulator_service.cc
  sqlite_job_store.cc
  sqlite_job_store_sql.cc
  sqlite_values.cc
  trainer_service.cc)
target_link_libraries(roboemu_server_lib PUBLIC
  roboemu_core roboemu_proto
  gRPC::grpc++ gRPC::grpc++_reflection protobuf::libprotobuf SQLite::SQLite3
  PostgreSQL::PostgreSQL
  absl::status absl::statusor absl::strings absl::str_format
  absl::synchronization absl::time absl::flat_hash_map)

# ServerStatus reports it.
target_compile_definitions(roboemu_server_lib PRIVATE
  ROBOEMU_VERSION="${PROJECT_VERSION}")

add_executable(roboemu-server main.cc)
target_link_libraries(roboemu-server PRIVATE roboemu_server_lib)

foreach(name auth grpc_status log proto_conversions sqlite_job_store
    job_manager job_store_contract job_store_factory postgres_job_store)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    roboemu_add_test(server_${name}_test SOURCES ${name}_test.cc
      LIBS roboemu_server_lib roboemu_testing)
  endif()
endforeach()
